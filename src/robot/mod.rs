//! Robot description files (TOML) and the built-in default dual arm.

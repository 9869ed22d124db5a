//! Level I: the .task language.

//! The JSON outputs' versions and schemas. Every document duet prints with
//! `--format json` (and summary.json, compare.json) is one [`Output`],
//! serialized through [`Versioned`], which puts the output's
//! `schema_version` first; [`schema`] is the JSON Schema of that very
//! serialization, generated from the same types (schemars), every object
//! closed to fields it does not name. When an output's fields change, its
//! `SCHEMA_VERSION` goes up by one (the versions: docs/cli.md).

use schemars::{JsonSchema, Schema, SchemaGenerator};
use serde::Serialize;

/// A document duet writes as JSON.
pub trait Output: Serialize + JsonSchema {
    /// What `duet schema` calls it: `summary`, `plan`, `check`, `compare`.
    const NAME: &'static str;
    /// The version of its schema, raised with every change of its fields.
    const SCHEMA_VERSION: u32;
}

/// An output as it is written: its fields after `schema_version`.
pub struct Versioned<'a, T: ?Sized>(pub &'a T);

impl<T: Output> Serialize for Versioned<'_, T> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        #[derive(Serialize)]
        struct Written<'a, T> {
            schema_version: u32,
            #[serde(flatten)]
            body: &'a T,
        }
        Written {
            schema_version: T::SCHEMA_VERSION,
            body: self.0,
        }
        .serialize(s)
    }
}

impl<T: Output> JsonSchema for Versioned<'_, T> {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        T::schema_name()
    }

    fn json_schema(generator: &mut SchemaGenerator) -> Schema {
        let mut schema = T::json_schema(generator);
        let version = serde_json::json!({
            "description": "The version of this document's schema; it goes up with every change of its fields.",
            "type": "integer",
            "const": T::SCHEMA_VERSION,
        });
        if let Some(properties) = schema
            .ensure_object()
            .entry("properties")
            .or_insert_with(|| serde_json::json!({}))
            .as_object_mut()
        {
            properties.insert("schema_version".into(), version);
        }
        if let Some(required) = schema
            .ensure_object()
            .entry("required")
            .or_insert_with(|| serde_json::json!([]))
            .as_array_mut()
        {
            required.insert(0, "schema_version".into());
        }
        schema
    }
}

/// The JSON Schema (draft 2020-12) of `T` as [`Versioned`] writes it.
pub fn schema<T: Output>() -> Schema {
    let mut schema = SchemaGenerator::default().into_root_schema_for::<Versioned<T>>();
    schema.insert(
        "title".into(),
        format!("duet {} (schema version {})", T::NAME, T::SCHEMA_VERSION).into(),
    );
    schema
}

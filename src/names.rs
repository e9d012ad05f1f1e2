//! The names of the request enums (`Mode`, `Criterion`, `FlightModel`, `Status`): serde's
//! `rename_all` derives them, each enum's `name()` spells them once, and parsing goes through
//! serde, so no name is written twice.

use serde::de::value::{Error, StrDeserializer};
use serde::de::{DeserializeOwned, IntoDeserializer};

/// Parses `s` as the unit variant of `T` with that serde name (aliases included); the error
/// names the field `what` and the accepted `names`.
pub fn parse_name<T: DeserializeOwned>(what: &str, s: &str, names: &[&str]) -> Result<T, String> {
    let de: StrDeserializer<'_, Error> = s.into_deserializer();
    T::deserialize(de).map_err(|_| format!("{what} must be one of {}, got '{s}'", names.join(", ")))
}

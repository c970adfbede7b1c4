//! The check that a value about to be written as JSON holds finite numbers only.
//!
//! serde_json writes a NaN or an infinite `f32`/`f64` as `null`, silently; airlube's outputs
//! hold finite numbers only (a missing value is an `Option` that is `None`, written `null` on
//! purpose). [`check`] walks any [`Serialize`] value with [`Checker`], a [`Serializer`] that
//! writes nothing, and stops at the first number that is not finite with
//! [`FiniteError::NonFinite`], naming its JSON path: `emissions.cii_attained_g_per_t_nm`,
//! `supplies[1].npv_usd`. The path follows the JSON serde_json writes: a struct's fields and a
//! map's keys are `.key`, a sequence's or tuple's elements `[i]`, an enum's variant with data
//! its variant name as a key (`{"Variant": …}`); newtypes and `Some` are transparent.

use serde::ser::{self, Serialize, Serializer};

/// Why a value cannot be written as JSON of finite numbers.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FiniteError {
    /// A number that is NaN or infinite.
    #[error("key {} is {value}; outputs hold finite numbers only", shown(path))]
    NonFinite {
        /// Its JSON path (`emissions.cii_attained_g_per_t_nm`, `supplies[1].npv_usd`; empty for
        /// the value itself).
        path: String,
        /// The number (NaN, `inf` or `-inf`).
        value: f64,
    },
    /// The value's own `Serialize` failed, or a map key is not a string, a number, a boolean or
    /// a unit variant (JSON keys are strings).
    #[error("at {}: {message}", shown(path))]
    Unserialisable {
        /// The JSON path where it failed.
        path: String,
        /// What failed.
        message: String,
    },
}

impl ser::Error for FiniteError {
    fn custom<T: std::fmt::Display>(msg: T) -> Self {
        FiniteError::Unserialisable {
            path: String::new(),
            message: msg.to_string(),
        }
    }
}

/// A JSON path as messages name it: `(top level)` for the empty path (the value itself).
pub fn shown(path: &str) -> &str {
    if path.is_empty() {
        "(top level)"
    } else {
        path
    }
}

/// Checks that `value` holds finite numbers only; see the module documentation.
pub fn check<T: Serialize + ?Sized>(value: &T) -> Result<(), FiniteError> {
    let mut path = Vec::new();
    value.serialize(Checker { path: &mut path })
}

/// One step of a JSON path.
#[derive(Debug, Clone)]
enum Step {
    /// A struct field, map key or variant name.
    Key(String),
    /// A sequence or tuple element.
    Index(usize),
}

/// The path `steps` as text: `a.b[2].c`.
fn path_text(steps: &[Step]) -> String {
    let mut out = String::new();
    for step in steps {
        match step {
            Step::Key(k) => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(k);
            }
            Step::Index(i) => out.push_str(&format!("[{i}]")),
        }
    }
    out
}

/// The [`Serializer`] of [`check`]: writes nothing, fails on the first number that is not
/// finite. It stands at one place of the value, whose path it extends while it walks the
/// value's parts.
#[derive(Debug)]
pub struct Checker<'a> {
    /// The path from the top level to the place being checked.
    path: &'a mut Vec<Step>,
}

impl<'a> Checker<'a> {
    /// `value` if finite, else the error naming the current path.
    fn number(self, value: f64) -> Result<(), FiniteError> {
        if value.is_finite() {
            Ok(())
        } else {
            Err(FiniteError::NonFinite {
                path: path_text(self.path),
                value,
            })
        }
    }

    /// `value` checked under the extra step `step`; a failure of its own `Serialize` is placed
    /// there.
    fn under<T: Serialize + ?Sized>(self, step: Step, value: &T) -> Result<(), FiniteError> {
        self.path.push(step);
        match value.serialize(Checker {
            path: &mut *self.path,
        }) {
            Ok(()) => {
                self.path.pop();
                Ok(())
            }
            Err(FiniteError::Unserialisable { path, message }) if path.is_empty() => {
                Err(FiniteError::Unserialisable {
                    path: path_text(self.path),
                    message,
                })
            }
            Err(e) => Err(e),
        }
    }

    /// The compound checker of a sequence, map or struct at this place; `variant`: an enum
    /// variant's name, a key step it adds until its end.
    fn compound(self, variant: Option<&'static str>) -> Compound<'a> {
        let opened = variant.is_some();
        if let Some(v) = variant {
            self.path.push(Step::Key(v.to_string()));
        }
        Compound {
            path: self.path,
            index: 0,
            key: None,
            opened,
        }
    }
}

/// The checker of a compound value (sequence, tuple, map, struct, variant with data): checks
/// each element under its index or key.
#[derive(Debug)]
pub struct Compound<'a> {
    /// The path to the compound value.
    path: &'a mut Vec<Step>,
    /// The index of the next element of a sequence or tuple.
    index: usize,
    /// The key of a map entry whose value comes next.
    key: Option<String>,
    /// Whether a variant's name was added to the path (removed at the end).
    opened: bool,
}

impl Compound<'_> {
    /// The next element, under its index.
    fn element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), FiniteError> {
        let i = self.index;
        self.index += 1;
        Checker {
            path: &mut *self.path,
        }
        .under(Step::Index(i), value)
    }

    /// A field, under its name.
    fn field<T: Serialize + ?Sized>(
        &mut self,
        name: &'static str,
        value: &T,
    ) -> Result<(), FiniteError> {
        Checker {
            path: &mut *self.path,
        }
        .under(Step::Key(name.to_string()), value)
    }

    /// Ends the compound value: removes a variant's name from the path.
    fn close(self) -> Result<(), FiniteError> {
        if self.opened {
            self.path.pop();
        }
        Ok(())
    }
}

impl<'a> Serializer for Checker<'a> {
    type Ok = ();
    type Error = FiniteError;
    type SerializeSeq = Compound<'a>;
    type SerializeTuple = Compound<'a>;
    type SerializeTupleStruct = Compound<'a>;
    type SerializeTupleVariant = Compound<'a>;
    type SerializeMap = Compound<'a>;
    type SerializeStruct = Compound<'a>;
    type SerializeStructVariant = Compound<'a>;

    fn serialize_bool(self, _: bool) -> Result<(), FiniteError> {
        Ok(())
    }
    fn serialize_i8(self, _: i8) -> Result<(), FiniteError> {
        Ok(())
    }
    fn serialize_i16(self, _: i16) -> Result<(), FiniteError> {
        Ok(())
    }
    fn serialize_i32(self, _: i32) -> Result<(), FiniteError> {
        Ok(())
    }
    fn serialize_i64(self, _: i64) -> Result<(), FiniteError> {
        Ok(())
    }
    fn serialize_i128(self, _: i128) -> Result<(), FiniteError> {
        Ok(())
    }
    fn serialize_u8(self, _: u8) -> Result<(), FiniteError> {
        Ok(())
    }
    fn serialize_u16(self, _: u16) -> Result<(), FiniteError> {
        Ok(())
    }
    fn serialize_u32(self, _: u32) -> Result<(), FiniteError> {
        Ok(())
    }
    fn serialize_u64(self, _: u64) -> Result<(), FiniteError> {
        Ok(())
    }
    fn serialize_u128(self, _: u128) -> Result<(), FiniteError> {
        Ok(())
    }
    fn serialize_f32(self, v: f32) -> Result<(), FiniteError> {
        self.number(f64::from(v))
    }
    fn serialize_f64(self, v: f64) -> Result<(), FiniteError> {
        self.number(v)
    }
    fn serialize_char(self, _: char) -> Result<(), FiniteError> {
        Ok(())
    }
    fn serialize_str(self, _: &str) -> Result<(), FiniteError> {
        Ok(())
    }
    fn serialize_bytes(self, _: &[u8]) -> Result<(), FiniteError> {
        Ok(())
    }
    fn serialize_none(self) -> Result<(), FiniteError> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), FiniteError> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), FiniteError> {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), FiniteError> {
        Ok(())
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
    ) -> Result<(), FiniteError> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<(), FiniteError> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        value: &T,
    ) -> Result<(), FiniteError> {
        self.under(Step::Key(variant.to_string()), value)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Compound<'a>, FiniteError> {
        Ok(self.compound(None))
    }
    fn serialize_tuple(self, _: usize) -> Result<Compound<'a>, FiniteError> {
        Ok(self.compound(None))
    }
    fn serialize_tuple_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> Result<Compound<'a>, FiniteError> {
        Ok(self.compound(None))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        _: usize,
    ) -> Result<Compound<'a>, FiniteError> {
        Ok(self.compound(Some(variant)))
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Compound<'a>, FiniteError> {
        Ok(self.compound(None))
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, FiniteError> {
        Ok(self.compound(None))
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        _: usize,
    ) -> Result<Compound<'a>, FiniteError> {
        Ok(self.compound(Some(variant)))
    }
}

impl ser::SerializeSeq for Compound<'_> {
    type Ok = ();
    type Error = FiniteError;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), FiniteError> {
        self.element(value)
    }
    fn end(self) -> Result<(), FiniteError> {
        self.close()
    }
}

impl ser::SerializeTuple for Compound<'_> {
    type Ok = ();
    type Error = FiniteError;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), FiniteError> {
        self.element(value)
    }
    fn end(self) -> Result<(), FiniteError> {
        self.close()
    }
}

impl ser::SerializeTupleStruct for Compound<'_> {
    type Ok = ();
    type Error = FiniteError;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), FiniteError> {
        self.element(value)
    }
    fn end(self) -> Result<(), FiniteError> {
        self.close()
    }
}

impl ser::SerializeTupleVariant for Compound<'_> {
    type Ok = ();
    type Error = FiniteError;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), FiniteError> {
        self.element(value)
    }
    fn end(self) -> Result<(), FiniteError> {
        self.close()
    }
}

impl ser::SerializeMap for Compound<'_> {
    type Ok = ();
    type Error = FiniteError;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), FiniteError> {
        match key.serialize(KeyText) {
            Ok(k) => {
                self.key = Some(k);
                Ok(())
            }
            Err(KeyFault::NonFinite(value)) => Err(FiniteError::NonFinite {
                path: path_text(self.path),
                value,
            }),
            Err(KeyFault::Other(message)) => Err(FiniteError::Unserialisable {
                path: path_text(self.path),
                message,
            }),
        }
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), FiniteError> {
        let key = self.key.take().unwrap_or_else(|| "?".to_string());
        Checker {
            path: &mut *self.path,
        }
        .under(Step::Key(key), value)
    }
    fn end(self) -> Result<(), FiniteError> {
        self.close()
    }
}

impl ser::SerializeStruct for Compound<'_> {
    type Ok = ();
    type Error = FiniteError;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        name: &'static str,
        value: &T,
    ) -> Result<(), FiniteError> {
        self.field(name, value)
    }
    fn end(self) -> Result<(), FiniteError> {
        self.close()
    }
}

impl ser::SerializeStructVariant for Compound<'_> {
    type Ok = ();
    type Error = FiniteError;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        name: &'static str,
        value: &T,
    ) -> Result<(), FiniteError> {
        self.field(name, value)
    }
    fn end(self) -> Result<(), FiniteError> {
        self.close()
    }
}

/// Why a map key has no text.
#[derive(Debug)]
enum KeyFault {
    /// A key that is a number but not finite.
    NonFinite(f64),
    /// A key JSON cannot hold (a sequence, a map, …), or a failing `Serialize`.
    Other(String),
}

impl std::fmt::Display for KeyFault {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            KeyFault::NonFinite(v) => write!(f, "map key {v} is not finite"),
            KeyFault::Other(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for KeyFault {}

impl ser::Error for KeyFault {
    fn custom<T: std::fmt::Display>(msg: T) -> Self {
        KeyFault::Other(msg.to_string())
    }
}

/// The [`Serializer`] of a map key: its text, as serde_json writes it (strings, numbers,
/// booleans, characters, unit variants by name; newtypes transparent).
struct KeyText;

/// The error of a key JSON cannot hold.
fn not_a_key(what: &str) -> KeyFault {
    KeyFault::Other(format!(
        "a map key must be a string or a number, not {what}"
    ))
}

impl Serializer for KeyText {
    type Ok = String;
    type Error = KeyFault;
    type SerializeSeq = ser::Impossible<String, KeyFault>;
    type SerializeTuple = ser::Impossible<String, KeyFault>;
    type SerializeTupleStruct = ser::Impossible<String, KeyFault>;
    type SerializeTupleVariant = ser::Impossible<String, KeyFault>;
    type SerializeMap = ser::Impossible<String, KeyFault>;
    type SerializeStruct = ser::Impossible<String, KeyFault>;
    type SerializeStructVariant = ser::Impossible<String, KeyFault>;

    fn serialize_bool(self, v: bool) -> Result<String, KeyFault> {
        Ok(v.to_string())
    }
    fn serialize_i8(self, v: i8) -> Result<String, KeyFault> {
        Ok(v.to_string())
    }
    fn serialize_i16(self, v: i16) -> Result<String, KeyFault> {
        Ok(v.to_string())
    }
    fn serialize_i32(self, v: i32) -> Result<String, KeyFault> {
        Ok(v.to_string())
    }
    fn serialize_i64(self, v: i64) -> Result<String, KeyFault> {
        Ok(v.to_string())
    }
    fn serialize_i128(self, v: i128) -> Result<String, KeyFault> {
        Ok(v.to_string())
    }
    fn serialize_u8(self, v: u8) -> Result<String, KeyFault> {
        Ok(v.to_string())
    }
    fn serialize_u16(self, v: u16) -> Result<String, KeyFault> {
        Ok(v.to_string())
    }
    fn serialize_u32(self, v: u32) -> Result<String, KeyFault> {
        Ok(v.to_string())
    }
    fn serialize_u64(self, v: u64) -> Result<String, KeyFault> {
        Ok(v.to_string())
    }
    fn serialize_u128(self, v: u128) -> Result<String, KeyFault> {
        Ok(v.to_string())
    }
    fn serialize_f32(self, v: f32) -> Result<String, KeyFault> {
        self.serialize_f64(f64::from(v))
    }
    fn serialize_f64(self, v: f64) -> Result<String, KeyFault> {
        if v.is_finite() {
            Ok(v.to_string())
        } else {
            Err(KeyFault::NonFinite(v))
        }
    }
    fn serialize_char(self, v: char) -> Result<String, KeyFault> {
        Ok(v.to_string())
    }
    fn serialize_str(self, v: &str) -> Result<String, KeyFault> {
        Ok(v.to_string())
    }
    fn serialize_bytes(self, _: &[u8]) -> Result<String, KeyFault> {
        Err(not_a_key("bytes"))
    }
    fn serialize_none(self) -> Result<String, KeyFault> {
        Err(not_a_key("null"))
    }
    fn serialize_some<T: Serialize + ?Sized>(self, _: &T) -> Result<String, KeyFault> {
        Err(not_a_key("an option"))
    }
    fn serialize_unit(self) -> Result<String, KeyFault> {
        Err(not_a_key("null"))
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<String, KeyFault> {
        Err(not_a_key("null"))
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
    ) -> Result<String, KeyFault> {
        Ok(variant.to_string())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<String, KeyFault> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> Result<String, KeyFault> {
        Err(not_a_key("an enum variant with data"))
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, KeyFault> {
        Err(not_a_key("a sequence"))
    }
    fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, KeyFault> {
        Err(not_a_key("a tuple"))
    }
    fn serialize_tuple_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleStruct, KeyFault> {
        Err(not_a_key("a tuple"))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleVariant, KeyFault> {
        Err(not_a_key("an enum variant with data"))
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, KeyFault> {
        Err(not_a_key("a map"))
    }
    fn serialize_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStruct, KeyFault> {
        Err(not_a_key("a struct"))
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStructVariant, KeyFault> {
        Err(not_a_key("an enum variant with data"))
    }
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;
    use std::path::Path;

    use serde::Serialize;

    use super::{check, FiniteError};
    use crate::outdir::atomic::{json_text, OutputError};

    #[derive(Serialize)]
    struct Supply {
        name: &'static str,
        npv_usd: f64,
        bins: Vec<Option<f64>>,
    }

    #[derive(Serialize)]
    struct Summary {
        study: &'static str,
        count: usize,
        supplies: BTreeMap<String, Vec<Supply>>,
        emissions: Option<Emissions>,
    }

    #[derive(Serialize)]
    struct Emissions {
        cii_attained_g_per_t_nm: f32,
        rating: Rating,
    }

    #[derive(Serialize)]
    enum Rating {
        Graded { letter: char, margin: f64 },
        Pair(f64, f64),
    }

    fn summary(npv: f64, cii: f32, margin: f64) -> Summary {
        let supply = |name, npv_usd| Supply {
            name,
            npv_usd,
            bins: vec![Some(1.0), None, Some(2.5)],
        };
        Summary {
            study: "bulker",
            count: 2,
            supplies: BTreeMap::from([(
                "air".to_string(),
                vec![supply("turbocharger", 1.0e6), supply("blower", npv)],
            )]),
            emissions: Some(Emissions {
                cii_attained_g_per_t_nm: cii,
                rating: Rating::Graded {
                    letter: 'C',
                    margin,
                },
            }),
        }
    }

    fn non_finite(path: &str, value: f64) -> FiniteError {
        FiniteError::NonFinite {
            path: path.to_string(),
            value,
        }
    }

    /// A NaN in a struct in a vector in a map is named by its whole path.
    #[test]
    fn nan_nested_in_a_vec_in_a_map_is_named_by_its_path() {
        let e = check(&summary(f64::NAN, 4.2, 0.1)).unwrap_err();
        let FiniteError::NonFinite { path, value } = &e else {
            panic!("{e:?}");
        };
        assert_eq!(path, "supplies.air[1].npv_usd");
        assert!(value.is_nan());
        assert_eq!(
            e.to_string(),
            "key supplies.air[1].npv_usd is NaN; outputs hold finite numbers only"
        );
        let mut bins = summary(1.0, 4.2, 0.1);
        bins.supplies.get_mut("air").unwrap()[0].bins[2] = Some(f64::NAN);
        let e = check(&bins).unwrap_err();
        assert!(
            matches!(&e, FiniteError::NonFinite { path, .. } if path == "supplies.air[0].bins[2]"),
            "{e:?}"
        );
    }

    /// Infinities of either sign and of `f32` are refused too, inside enum variants as well.
    #[test]
    fn infinities_are_refused() {
        assert_eq!(
            check(&summary(f64::INFINITY, 4.2, 0.1)).unwrap_err(),
            non_finite("supplies.air[1].npv_usd", f64::INFINITY)
        );
        assert_eq!(
            check(&summary(1.0, f32::NEG_INFINITY, 0.1)).unwrap_err(),
            non_finite("emissions.cii_attained_g_per_t_nm", f64::NEG_INFINITY)
        );
        assert_eq!(
            check(&summary(1.0, 4.2, f64::INFINITY)).unwrap_err(),
            non_finite("emissions.rating.Graded.margin", f64::INFINITY)
        );
        assert_eq!(
            check(&Rating::Pair(1.0, -f64::INFINITY)).unwrap_err(),
            non_finite("Pair[1]", f64::NEG_INFINITY)
        );
        assert_eq!(
            check(&[(0.5, f64::INFINITY)]).unwrap_err(),
            non_finite("[0][1]", f64::INFINITY)
        );
        let e = check(&f64::NAN).unwrap_err();
        assert!(e.to_string().starts_with("key (top level) is NaN"), "{e}");
    }

    /// Finite values pass, with `None`, extreme and subnormal numbers, map keys of every
    /// scalar kind.
    #[test]
    fn finite_values_pass() {
        assert_eq!(check(&summary(-3.0e300, f32::MAX, 5e-324)), Ok(()));
        assert_eq!(check(&Option::<f64>::None), Ok(()));
        assert_eq!(check(&BTreeMap::from([(1u8, 2.0), (2, 3.0)])), Ok(()));
        assert_eq!(check(&BTreeMap::from([(true, vec![0.0])])), Ok(()));
        let e = check(&BTreeMap::from([(1u8, vec![0.0, f64::NAN])])).unwrap_err();
        assert!(
            matches!(&e, FiniteError::NonFinite { path, value } if path == "1[1]" && value.is_nan()),
            "{e:?}"
        );
    }

    /// A map key JSON cannot hold, or a failing `Serialize`, is an error of its own naming where
    /// it failed, not a pass.
    #[test]
    fn keys_json_cannot_hold_and_failing_serialize_are_refused() {
        let e = check(&BTreeMap::from([((1, 2), 3.0)])).unwrap_err();
        assert!(matches!(e, FiniteError::Unserialisable { .. }), "{e:?}");
        struct Fails;
        impl Serialize for Fails {
            fn serialize<S: serde::Serializer>(&self, _: S) -> Result<S::Ok, S::Error> {
                Err(serde::ser::Error::custom("no"))
            }
        }
        let e = check(&[vec![], vec![Fails]]).unwrap_err();
        assert_eq!(
            e,
            FiniteError::Unserialisable {
                path: "[1][0]".into(),
                message: "no".into()
            }
        );
    }

    /// `json_text` of a typed struct with a NaN field is the typed error naming the file and the
    /// key, never a `null` in the file.
    #[test]
    fn json_text_refuses_a_nan_field() {
        let e = json_text(Path::new("out/summary.json"), &summary(1.0, f32::NAN, 0.1)).unwrap_err();
        let OutputError::NonFinite { path, key, value } = &e else {
            panic!("{e:?}");
        };
        assert_eq!(path, Path::new("out/summary.json"));
        assert_eq!(key, "emissions.cii_attained_g_per_t_nm");
        assert!(value.is_nan());
        assert_eq!(
            e.to_string(),
            "out/summary.json: key emissions.cii_attained_g_per_t_nm is NaN; outputs hold finite numbers only"
        );
        let text = json_text(Path::new("a.json"), &summary(1.0, 4.5, 0.1)).unwrap();
        assert!(text.contains("\"cii_attained_g_per_t_nm\": 4.5"), "{text}");
        assert!(text.contains("\"npv_usd\": 1.0"), "{text}");
    }
}

//! Report tables from `Serialize` rows: each row is a struct (or a map, e.g. with a
//! `#[serde(flatten)]` field) whose fields are the table's columns, in order and under their
//! serde names. The row type declares the table once: the same struct gives the CSV header, the
//! Parquet schema and the values.
//!
//! The schema (column names and types) is read from a template row (`T::default()`), so a table
//! without rows still has its columns. A field's serde type gives its column type:
//!
//! | field | column |
//! |---|---|
//! | `f64`, `f32` | [`Column::F64`] |
//! | `u8` … `u64`, `usize` | [`Column::U64`] |
//! | `String`, `&str`, a unit enum variant (its serde name) | [`Column::Str`] |
//! | a sequence of text (e.g. the violated limits) | [`Column::Str`], `;`-joined |
//! | `bool` | [`Column::Bool`] |
//! | `Option<f64>` with `serialize_with = "nullable_f64"` | [`Column::OptF64`] |
//! | `Option<bool>` with `serialize_with = "nullable_bool"` | [`Column::OptBool`] |
//!
//! An `Option` without one of the two markers is refused: its column's type would depend on
//! whether the template has a value. Anything else (a nested struct, a signed integer, a map
//! value) is refused with the field's name.

use std::fmt;

use serde::ser::{self, Impossible, Serialize, SerializeMap, SerializeSeq, SerializeStruct};

use super::Column;
use crate::outdir::atomic::OutputError;

/// Newtype-struct name by which [`nullable_f64`] tells the table serializer its column type.
const NULLABLE_F64: &str = "airlube::table::NullableF64";
/// Newtype-struct name by which [`nullable_bool`] tells the table serializer its column type.
const NULLABLE_BOOL: &str = "airlube::table::NullableBool";

/// `serialize_with` for an `Option<f64>` table field: a nullable `f64` column ([`Column::OptF64`],
/// `None` an empty CSV field / a Parquet null). Other serializers (JSON) see the bare option.
pub fn nullable_f64<S: ser::Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_newtype_struct(NULLABLE_F64, v)
}

/// `serialize_with` for an `Option<bool>` table field: a nullable flag column
/// ([`Column::OptBool`]). Other serializers (JSON) see the bare option.
pub fn nullable_bool<S: ser::Serializer>(v: &Option<bool>, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_newtype_struct(NULLABLE_BOOL, v)
}

/// The columns of `rows`, one per field of the row type, in field order.
pub fn columns<T: Serialize + Default>(rows: &[T]) -> Result<Vec<Column>, OutputError> {
    let schema = cells(&T::default())?;
    let mut cols: Vec<Column> = schema
        .iter()
        .map(|(name, cell)| empty_column(name, cell, rows.len()))
        .collect::<Result<_, _>>()?;
    for (i, row) in rows.iter().enumerate() {
        let row = cells(row)?;
        if row.len() != cols.len() {
            return Err(frame_error(format!(
                "row {i} has {} fields, the table {}",
                row.len(),
                cols.len()
            )));
        }
        for ((name, cell), col) in row.into_iter().zip(cols.iter_mut()) {
            push(col, &name, cell)?;
        }
    }
    Ok(cols)
}

/// One serialised field value.
#[derive(Debug, Clone, PartialEq)]
enum Cell {
    F64(f64),
    U64(u64),
    Str(String),
    Bool(bool),
    /// `None` of a nullable column of the given type.
    Null(Nullable),
}

/// The type of a nullable column.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Nullable {
    F64,
    Bool,
}

fn frame_error(message: String) -> OutputError {
    OutputError::Frame { message }
}

/// The column, without rows, that a template field's cell declares.
fn empty_column(name: &str, cell: &Cell, rows: usize) -> Result<Column, OutputError> {
    let n = name.to_string();
    Ok(match cell {
        Cell::F64(_) => Column::F64(n, Vec::with_capacity(rows)),
        Cell::U64(_) => Column::U64(n, Vec::with_capacity(rows)),
        Cell::Str(_) => Column::Str(n, Vec::with_capacity(rows)),
        Cell::Bool(_) => Column::Bool(n, Vec::with_capacity(rows)),
        Cell::Null(Nullable::F64) => Column::OptF64(n, Vec::with_capacity(rows)),
        Cell::Null(Nullable::Bool) => Column::OptBool(n, Vec::with_capacity(rows)),
    })
}

/// Appends `cell` (field `name` of a row) to `col`, whose type it must have.
fn push(col: &mut Column, name: &str, cell: Cell) -> Result<(), OutputError> {
    if col.name() != name {
        return Err(frame_error(format!(
            "a row has field {name:?} where the table has column {:?}",
            col.name()
        )));
    }
    match (col, cell) {
        (Column::F64(_, v), Cell::F64(x)) => v.push(x),
        (Column::U64(_, v), Cell::U64(x)) => v.push(x),
        (Column::Str(_, v), Cell::Str(x)) => v.push(x),
        (Column::Bool(_, v), Cell::Bool(x)) => v.push(x),
        (Column::OptF64(_, v), Cell::F64(x)) => v.push(Some(x)),
        (Column::OptF64(_, v), Cell::Null(Nullable::F64)) => v.push(None),
        (Column::OptBool(_, v), Cell::Bool(x)) => v.push(Some(x)),
        (Column::OptBool(_, v), Cell::Null(Nullable::Bool)) => v.push(None),
        (_, cell) => {
            return Err(frame_error(format!(
                "field {name:?}: value {cell:?} does not fit its column's type"
            )))
        }
    }
    Ok(())
}

/// The (name, cell) pairs of one row.
fn cells<T: Serialize>(row: &T) -> Result<Vec<(String, Cell)>, OutputError> {
    row.serialize(RowSerializer)
        .map_err(|e| frame_error(format!("table row: {e}")))
}

/// Why a value cannot be a table row or cell.
#[derive(Debug)]
struct TableError(String);

impl fmt::Display for TableError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for TableError {}

impl ser::Error for TableError {
    fn custom<M: fmt::Display>(msg: M) -> Self {
        TableError(msg.to_string())
    }
}

fn unsupported<T>(what: &str) -> Result<T, TableError> {
    Err(TableError(format!("{what} cannot be a table row or cell")))
}

/// Serializes a row: a struct or a map with text keys.
struct RowSerializer;

/// The fields of a row being serialised; `key` is a map entry's pending key.
#[derive(Default)]
struct RowFields {
    fields: Vec<(String, Cell)>,
    key: Option<String>,
}

impl RowFields {
    fn field<T: Serialize + ?Sized>(&mut self, name: String, value: &T) -> Result<(), TableError> {
        let cell = value
            .serialize(CellSerializer { nullable: None })
            .map_err(|e| TableError(format!("field {name:?}: {e}")))?;
        self.fields.push((name, cell));
        Ok(())
    }
}

impl SerializeStruct for RowFields {
    type Ok = Vec<(String, Cell)>;
    type Error = TableError;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), TableError> {
        self.field(key.to_string(), value)
    }
    fn end(self) -> Result<Self::Ok, TableError> {
        Ok(self.fields)
    }
}

impl SerializeMap for RowFields {
    type Ok = Vec<(String, Cell)>;
    type Error = TableError;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), TableError> {
        match key.serialize(CellSerializer { nullable: None })? {
            Cell::Str(k) => {
                self.key = Some(k);
                Ok(())
            }
            other @ Cell::F64(_)
            | other @ Cell::U64(_)
            | other @ Cell::Bool(_)
            | other @ Cell::Null(_) => Err(TableError(format!("map key {other:?} is not text"))),
        }
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), TableError> {
        let key = self
            .key
            .take()
            .ok_or_else(|| TableError("map value without a key".into()))?;
        self.field(key, value)
    }
    fn end(self) -> Result<Self::Ok, TableError> {
        Ok(self.fields)
    }
}

/// A `;`-joined text cell from a sequence of text.
struct TextSeq(Vec<String>);

impl SerializeSeq for TextSeq {
    type Ok = Cell;
    type Error = TableError;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), TableError> {
        match value.serialize(CellSerializer { nullable: None })? {
            Cell::Str(s) => {
                self.0.push(s);
                Ok(())
            }
            other @ Cell::F64(_)
            | other @ Cell::U64(_)
            | other @ Cell::Bool(_)
            | other @ Cell::Null(_) => Err(TableError(format!(
                "a sequence element {other:?} is not text"
            ))),
        }
    }
    fn end(self) -> Result<Cell, TableError> {
        Ok(Cell::Str(self.0.join(";")))
    }
}

/// Serializes one field value into a [`Cell`]; `nullable` is the column type a
/// [`nullable_f64`] / [`nullable_bool`] marker declared for a `None`.
struct CellSerializer {
    nullable: Option<Nullable>,
}

/// Implements a serializer's methods for the scalar types it refuses.
macro_rules! refuse_scalars {
    ($($method:ident: $t:ty),*) => {
        $(fn $method(self, _: $t) -> Result<Self::Ok, TableError> {
            unsupported(concat!("a value of type ", stringify!($t)))
        })*
    };
}

/// Implements the serializer methods that both serializers refuse: unit values, data-carrying
/// enum variants, tuples and struct variants.
macro_rules! refuse_compounds {
    () => {
        fn serialize_unit(self) -> Result<Self::Ok, TableError> {
            unsupported("a unit value")
        }
        fn serialize_unit_struct(self, _: &'static str) -> Result<Self::Ok, TableError> {
            unsupported("a unit struct")
        }
        fn serialize_newtype_variant<T: Serialize + ?Sized>(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: &T,
        ) -> Result<Self::Ok, TableError> {
            unsupported("an enum variant with data")
        }
        fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, TableError> {
            unsupported("a tuple")
        }
        fn serialize_tuple_struct(
            self,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeTupleStruct, TableError> {
            unsupported("a tuple struct")
        }
        fn serialize_tuple_variant(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeTupleVariant, TableError> {
            unsupported("a tuple variant")
        }
        fn serialize_struct_variant(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeStructVariant, TableError> {
            unsupported("a struct variant")
        }
    };
}

impl ser::Serializer for RowSerializer {
    type Ok = Vec<(String, Cell)>;
    type Error = TableError;
    type SerializeSeq = Impossible<Self::Ok, TableError>;
    type SerializeTuple = Impossible<Self::Ok, TableError>;
    type SerializeTupleStruct = Impossible<Self::Ok, TableError>;
    type SerializeTupleVariant = Impossible<Self::Ok, TableError>;
    type SerializeMap = RowFields;
    type SerializeStruct = RowFields;
    type SerializeStructVariant = Impossible<Self::Ok, TableError>;

    refuse_scalars!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16,
        serialize_i32: i32, serialize_i64: i64, serialize_u8: u8, serialize_u16: u16,
        serialize_u32: u32, serialize_u64: u64, serialize_f32: f32, serialize_f64: f64,
        serialize_char: char, serialize_str: &str, serialize_bytes: &[u8]);

    fn serialize_none(self) -> Result<Self::Ok, TableError> {
        unsupported("a missing row")
    }
    fn serialize_some<T: Serialize + ?Sized>(self, _: &T) -> Result<Self::Ok, TableError> {
        unsupported("an optional row")
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
    ) -> Result<Self::Ok, TableError> {
        unsupported("an enum variant")
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<Self::Ok, TableError> {
        value.serialize(self)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, TableError> {
        unsupported("a sequence")
    }
    fn serialize_map(self, _: Option<usize>) -> Result<RowFields, TableError> {
        Ok(RowFields::default())
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<RowFields, TableError> {
        Ok(RowFields::default())
    }

    refuse_compounds!();
}

impl ser::Serializer for CellSerializer {
    type Ok = Cell;
    type Error = TableError;
    type SerializeSeq = TextSeq;
    type SerializeTuple = Impossible<Cell, TableError>;
    type SerializeTupleStruct = Impossible<Cell, TableError>;
    type SerializeTupleVariant = Impossible<Cell, TableError>;
    type SerializeMap = Impossible<Cell, TableError>;
    type SerializeStruct = Impossible<Cell, TableError>;
    type SerializeStructVariant = Impossible<Cell, TableError>;

    refuse_scalars!(serialize_i8: i8, serialize_i16: i16, serialize_i32: i32,
        serialize_i64: i64, serialize_bytes: &[u8]);

    fn serialize_bool(self, v: bool) -> Result<Cell, TableError> {
        Ok(Cell::Bool(v))
    }
    fn serialize_u8(self, v: u8) -> Result<Cell, TableError> {
        Ok(Cell::U64(v.into()))
    }
    fn serialize_u16(self, v: u16) -> Result<Cell, TableError> {
        Ok(Cell::U64(v.into()))
    }
    fn serialize_u32(self, v: u32) -> Result<Cell, TableError> {
        Ok(Cell::U64(v.into()))
    }
    fn serialize_u64(self, v: u64) -> Result<Cell, TableError> {
        Ok(Cell::U64(v))
    }
    fn serialize_f32(self, v: f32) -> Result<Cell, TableError> {
        Ok(Cell::F64(v.into()))
    }
    fn serialize_f64(self, v: f64) -> Result<Cell, TableError> {
        Ok(Cell::F64(v))
    }
    fn serialize_char(self, v: char) -> Result<Cell, TableError> {
        Ok(Cell::Str(v.to_string()))
    }
    fn serialize_str(self, v: &str) -> Result<Cell, TableError> {
        Ok(Cell::Str(v.to_string()))
    }
    fn serialize_none(self) -> Result<Cell, TableError> {
        self.nullable.map(Cell::Null).ok_or_else(|| {
            TableError(
                "an Option field needs serialize_with = nullable_f64 or nullable_bool".into(),
            )
        })
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<Cell, TableError> {
        if self.nullable.is_none() {
            return self.serialize_none();
        }
        value.serialize(CellSerializer { nullable: None })
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
    ) -> Result<Cell, TableError> {
        Ok(Cell::Str(variant.to_string()))
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        name: &'static str,
        value: &T,
    ) -> Result<Cell, TableError> {
        let nullable = match name {
            NULLABLE_F64 => Some(Nullable::F64),
            NULLABLE_BOOL => Some(Nullable::Bool),
            _ => self.nullable,
        };
        value.serialize(CellSerializer { nullable })
    }
    fn serialize_seq(self, len: Option<usize>) -> Result<TextSeq, TableError> {
        Ok(TextSeq(Vec::with_capacity(len.unwrap_or(0))))
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, TableError> {
        unsupported("a map")
    }
    fn serialize_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStruct, TableError> {
        unsupported("a nested struct")
    }

    refuse_compounds!();
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Serialize;

    #[derive(Serialize, Default)]
    struct Row<'a> {
        name: &'a str,
        count: u64,
        #[serde(rename = "x_m")]
        x: f64,
        #[serde(serialize_with = "nullable_f64")]
        y_m: Option<f64>,
        ok: bool,
        #[serde(serialize_with = "nullable_bool")]
        flag: Option<bool>,
        violated: Vec<&'a str>,
    }

    #[test]
    fn fields_become_typed_columns_in_order() {
        let rows = [
            Row {
                name: "a",
                count: 3,
                x: 1.5,
                y_m: None,
                ok: true,
                flag: Some(false),
                violated: vec!["afr_min", "t_exh_max"],
            },
            Row {
                name: "b",
                count: 4,
                x: -2.0,
                y_m: Some(0.25),
                ok: false,
                flag: None,
                violated: vec![],
            },
        ];
        let cols = columns(&rows).unwrap();
        assert_eq!(
            cols,
            vec![
                Column::Str("name".into(), vec!["a".into(), "b".into()]),
                Column::U64("count".into(), vec![3, 4]),
                Column::F64("x_m".into(), vec![1.5, -2.0]),
                Column::OptF64("y_m".into(), vec![None, Some(0.25)]),
                Column::Bool("ok".into(), vec![true, false]),
                Column::OptBool("flag".into(), vec![Some(false), None]),
                Column::Str(
                    "violated".into(),
                    vec!["afr_min;t_exh_max".into(), String::new()]
                ),
            ]
        );
    }

    #[test]
    fn no_rows_still_give_every_column() {
        let cols = columns::<Row<'_>>(&[]).unwrap();
        let names: Vec<&str> = cols.iter().map(Column::name).collect();
        assert_eq!(
            names,
            ["name", "count", "x_m", "y_m", "ok", "flag", "violated"]
        );
        assert!(matches!(&cols[3], Column::OptF64(_, v) if v.is_empty()));
    }

    #[test]
    fn an_unmarked_option_is_refused_with_its_field() {
        #[derive(Serialize, Default)]
        struct Bad {
            z: Option<f64>,
        }
        let e = columns(&[Bad { z: Some(1.0) }]).unwrap_err().to_string();
        assert!(e.contains("\"z\"") && e.contains("nullable_f64"), "{e}");
    }

    #[test]
    fn the_markers_are_transparent_to_json() {
        let r = Row {
            y_m: Some(2.0),
            ..Row::default()
        };
        let v = serde_json::to_value(&r).unwrap();
        assert_eq!(v["y_m"], 2.0);
        assert_eq!(v["flag"], serde_json::Value::Null);
    }
}

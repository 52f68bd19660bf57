//! The number format of every output file, and the one serializer that applies it.
//!
//! Rows are typed: numbers are `f64` (an absent value `None`), statuses and classes enums. For
//! CSV each row goes through [`Cells`], which writes every `f64` as [`num`] (fixed-point, one
//! format for every column), a [`Sci`] as [`sci`] (the columns of errors and singular values,
//! which span many decades) and `None` or a value that is not finite as an empty cell; JSON
//! serializes the same rows as they are (numbers as numbers, absent and non-finite values as
//! `null`), and the tables for the terminal read them.

use crate::io::DECIMALS;
use serde::ser::{
    Serialize, SerializeSeq, SerializeStruct, SerializeTuple, SerializeTupleStruct, Serializer,
};

/// Why an output could not be rendered.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// The CSV writer refused a row (e.g. a row of another length than the header).
    #[error("cannot write the CSV table: {0}")]
    Csv(#[from] ::csv::Error),
    /// The CSV writer could not hand back its buffer.
    #[error("cannot write the CSV table: {0}")]
    CsvBuffer(String),
    /// The JSON serializer failed.
    #[error("cannot write JSON: {0}")]
    Json(#[from] serde_json::Error),
    /// The YAML serializer failed.
    #[error("cannot write YAML: {0}")]
    Yaml(#[from] serde_yaml::Error),
}

impl ReportError {
    /// The process exit code for this error: an internal failure (the rows are ours).
    pub fn exit_code(&self) -> i32 {
        crate::exit_codes::INTERNAL
    }
}

/// A number for CSV, in one format for every column it is used in: fixed-point with
/// [`DECIMALS`] decimals, trailing zeros trimmed, never `-0` (a value that rounds to zero is
/// `0`); an empty cell for a value that is not finite (the row's status or note columns say
/// why). Spreadsheets and strict CSV readers parse every such cell.
pub(crate) fn num(x: f64) -> String {
    if !x.is_finite() {
        return String::new();
    }
    let s = format!("{x:.DECIMALS$}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" || s.is_empty() {
        "0".into()
    } else {
        s.to_string()
    }
}

/// A number for CSV columns of errors and other magnitudes that span many decades (closure
/// errors, singular values), in one format: scientific with six decimals (`1.234567e-15`,
/// zero as `0.000000e0`), an empty cell for a value that is not finite.
pub(crate) fn sci(x: f64) -> String {
    if x.is_finite() {
        format!("{:.6e}", x + 0.0)
    } else {
        String::new()
    }
}

/// A value that is finite, else `None`: an empty cell, JSON `null`.
pub(crate) fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// A number of a column written in scientific notation ([`sci`]) in CSV; a plain number in
/// JSON.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
pub struct Sci(pub f64);

/// The name [`Sci`] serializes under, which [`Cells`] recognises.
const SCI: &str = "Sci";

impl Serialize for Sci {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_newtype_struct(SCI, &self.0)
    }
}

/// A row (or any value) serialized with the CSV number format: see the module's
/// documentation.
pub(crate) struct Cells<'a, T: ?Sized> {
    value: &'a T,
    scientific: bool,
}

impl<'a, T: ?Sized> Cells<'a, T> {
    /// `value` in the CSV number format.
    pub(crate) fn new(value: &'a T) -> Self {
        Cells {
            value,
            scientific: false,
        }
    }
}

impl<T: Serialize + ?Sized> Serialize for Cells<'_, T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.value.serialize(CellSerializer {
            inner: s,
            scientific: self.scientific,
        })
    }
}

/// The serializer behind [`Cells`]: numbers formatted, everything else handed on unchanged,
/// compound values (the row, its arrays) entered so that their fields are formatted too.
struct CellSerializer<S> {
    inner: S,
    scientific: bool,
}

impl<S> CellSerializer<S> {
    fn cell<'a, T: ?Sized>(&self, value: &'a T) -> Cells<'a, T> {
        Cells {
            value,
            scientific: self.scientific,
        }
    }
}

/// A compound value whose elements are formatted as [`Cells`].
struct Compound<C> {
    inner: C,
    scientific: bool,
}

impl<C> Compound<C> {
    fn cell<'a, T: ?Sized>(&self, value: &'a T) -> Cells<'a, T> {
        Cells {
            value,
            scientific: self.scientific,
        }
    }
}

macro_rules! forward {
    ($($method:ident($($arg:ident: $ty:ty),*);)*) => {
        $(fn $method(self, $($arg: $ty),*) -> Result<S::Ok, S::Error> {
            self.inner.$method($($arg),*)
        })*
    };
}

impl<S: Serializer> Serializer for CellSerializer<S> {
    type Ok = S::Ok;
    type Error = S::Error;
    type SerializeSeq = Compound<S::SerializeSeq>;
    type SerializeTuple = Compound<S::SerializeTuple>;
    type SerializeTupleStruct = Compound<S::SerializeTupleStruct>;
    type SerializeTupleVariant = S::SerializeTupleVariant;
    type SerializeMap = S::SerializeMap;
    type SerializeStruct = Compound<S::SerializeStruct>;
    type SerializeStructVariant = S::SerializeStructVariant;

    fn serialize_f64(self, v: f64) -> Result<S::Ok, S::Error> {
        let text = if self.scientific { sci(v) } else { num(v) };
        self.inner.serialize_str(&text)
    }
    fn serialize_f32(self, v: f32) -> Result<S::Ok, S::Error> {
        self.serialize_f64(f64::from(v))
    }
    fn serialize_some<T: Serialize + ?Sized>(self, v: &T) -> Result<S::Ok, S::Error> {
        v.serialize(self)
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        name: &'static str,
        v: &T,
    ) -> Result<S::Ok, S::Error> {
        let scientific = self.scientific || name == SCI;
        v.serialize(CellSerializer {
            inner: self.inner,
            scientific,
        })
    }
    fn serialize_seq(self, len: Option<usize>) -> Result<Self::SerializeSeq, S::Error> {
        Ok(Compound {
            inner: self.inner.serialize_seq(len)?,
            scientific: self.scientific,
        })
    }
    fn serialize_tuple(self, len: usize) -> Result<Self::SerializeTuple, S::Error> {
        Ok(Compound {
            inner: self.inner.serialize_tuple(len)?,
            scientific: self.scientific,
        })
    }
    fn serialize_tuple_struct(
        self,
        name: &'static str,
        len: usize,
    ) -> Result<Self::SerializeTupleStruct, S::Error> {
        Ok(Compound {
            inner: self.inner.serialize_tuple_struct(name, len)?,
            scientific: self.scientific,
        })
    }
    fn serialize_struct(
        self,
        name: &'static str,
        len: usize,
    ) -> Result<Self::SerializeStruct, S::Error> {
        Ok(Compound {
            inner: self.inner.serialize_struct(name, len)?,
            scientific: self.scientific,
        })
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        name: &'static str,
        index: u32,
        variant: &'static str,
        v: &T,
    ) -> Result<S::Ok, S::Error> {
        let v = self.cell(v);
        self.inner
            .serialize_newtype_variant(name, index, variant, &v)
    }
    fn serialize_tuple_variant(
        self,
        name: &'static str,
        index: u32,
        variant: &'static str,
        len: usize,
    ) -> Result<Self::SerializeTupleVariant, S::Error> {
        self.inner
            .serialize_tuple_variant(name, index, variant, len)
    }
    fn serialize_map(self, len: Option<usize>) -> Result<Self::SerializeMap, S::Error> {
        self.inner.serialize_map(len)
    }
    fn serialize_struct_variant(
        self,
        name: &'static str,
        index: u32,
        variant: &'static str,
        len: usize,
    ) -> Result<Self::SerializeStructVariant, S::Error> {
        self.inner
            .serialize_struct_variant(name, index, variant, len)
    }
    forward! {
        serialize_bool(v: bool);
        serialize_i8(v: i8);
        serialize_i16(v: i16);
        serialize_i32(v: i32);
        serialize_i64(v: i64);
        serialize_u8(v: u8);
        serialize_u16(v: u16);
        serialize_u32(v: u32);
        serialize_u64(v: u64);
        serialize_char(v: char);
        serialize_str(v: &str);
        serialize_bytes(v: &[u8]);
        serialize_none();
        serialize_unit();
        serialize_unit_struct(name: &'static str);
        serialize_unit_variant(name: &'static str, index: u32, variant: &'static str);
    }
}

/// The element-wise serializers of a [`Compound`] (sequences, tuples, tuple structs): each
/// element passes through [`Compound::cell`] on its way to the inner serializer.
macro_rules! compound_elements {
    ($($trait:ident :: $method:ident),+) => {$(
        impl<C: $trait> $trait for Compound<C> {
            type Ok = C::Ok;
            type Error = C::Error;
            fn $method<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), C::Error> {
                let v = self.cell(v);
                self.inner.$method(&v)
            }
            fn end(self) -> Result<C::Ok, C::Error> {
                self.inner.end()
            }
        }
    )+};
}

compound_elements!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field
);

impl<C: SerializeStruct> SerializeStruct for Compound<C> {
    type Ok = C::Ok;
    type Error = C::Error;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        v: &T,
    ) -> Result<(), C::Error> {
        let v = self.cell(v);
        self.inner.serialize_field(key, &v)
    }
    fn skip_field(&mut self, key: &'static str) -> Result<(), C::Error> {
        self.inner.skip_field(key)
    }
    fn end(self) -> Result<C::Ok, C::Error> {
        self.inner.end()
    }
}

/// `x` with `decimals` decimals, never `-0.000` (a value that rounds to zero is `0.000`); `-`
/// for a value that is not finite.
pub(crate) fn fixed(x: f64, decimals: usize) -> String {
    if !x.is_finite() {
        return "-".into();
    }
    let s = format!("{x:.decimals$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// A number of the URDF as short as it reads: up to 7 decimals, trailing zeros trimmed.
pub(crate) fn short(x: f64) -> String {
    let s = format!("{:.7}", x + 0.0);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip_to_their_precision() {
        for x in [1.0, -29.71352110243, 123456.5, 0.0, -2.5e-9, 1.5e9] {
            let back: f64 = num(x).parse().unwrap();
            assert!((back - x).abs() <= 0.5e-10, "{x} -> {}", num(x));
        }
        assert_eq!(num(2.5), "2.5");
        // one format: no exponent, no negative zero, non-finite as an empty cell
        assert_eq!(num(3.54e-4), "0.000354");
        assert_eq!(num(-2.640201e-14), "0");
        assert_eq!(num(-0.0), "0");
        assert_eq!(num(f64::NAN), "");
        assert_eq!(num(f64::INFINITY), "");
        for x in [1.661629672422e-15, 3.2e-9, -7.0] {
            let back: f64 = sci(x).parse().unwrap();
            assert!((back - x).abs() <= 1e-6 * x.abs(), "{x} -> {}", sci(x));
            assert!(sci(x).contains('e'));
        }
        assert_eq!(sci(0.0), "0.000000e0");
        assert_eq!(sci(-0.0), "0.000000e0");
        assert_eq!(sci(f64::NEG_INFINITY), "");
    }

    #[derive(serde::Serialize)]
    struct Row {
        name: &'static str,
        x: f64,
        absent: Option<f64>,
        unbounded: f64,
        error: Sci,
        pair: [f64; 2],
        count: usize,
        flag: bool,
    }

    const ROW: Row = Row {
        name: "a",
        x: -0.5,
        absent: None,
        unbounded: f64::INFINITY,
        error: Sci(3.25e-15),
        pair: [1.0 / 3.0, -1e-12],
        count: 7,
        flag: true,
    };

    #[test]
    fn cells_format_every_number_and_json_keeps_numbers() {
        let mut w = ::csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(Vec::new());
        w.serialize(Cells::new(&ROW)).unwrap();
        let text = String::from_utf8(w.into_inner().unwrap()).unwrap();
        assert_eq!(text, "a,-0.5,,,3.250000e-15,0.3333333333,0,7,true\n");
        let json = serde_json::to_value(&ROW).unwrap();
        assert_eq!(json["x"], -0.5);
        assert_eq!(json["absent"], serde_json::Value::Null);
        assert_eq!(json["unbounded"], serde_json::Value::Null);
        assert_eq!(json["error"], 3.25e-15);
    }
}

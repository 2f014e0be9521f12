//! Reading a fixed set of numeric attributes of one element.

use super::codec_error::RsiDecodeError;
use super::wire_number::parse_wire_f64;

/// `Element.Attribute` names as one static array, e.g. `field_names!("AIPos"; "A1", "A2")`.
macro_rules! field_names {
    ($el:literal; $($a:literal),* $(,)?) => { [$(concat!($el, ".", $a)),*] };
}
pub(crate) use field_names;

/// Read the attributes `names` out of `attributes` into `out` (wire units). Attributes not in `names`
/// are ignored (forward compatibility). `required` is a bit mask over `names`; a missing
/// required attribute, a duplicate, or a bad number is an error naming `fields[i]`.
pub(crate) fn read_attributes<const K: usize>(
    attributes: &[(&str, &str)],
    names: &[&str; K],
    fields: &[&'static str; K],
    required: u32,
    out: &mut [f64; K],
) -> Result<(), RsiDecodeError> {
    let mut seen = 0u32;
    for &(name, value) in attributes {
        if let Some(i) = names.iter().position(|n| *n == name) {
            if seen & (1 << i) != 0 {
                return Err(RsiDecodeError::DuplicateField { field: fields[i] });
            }
            seen |= 1 << i;
            out[i] = parse_wire_f64(value, fields[i])?;
        }
    }
    let missing = required & !seen;
    if missing != 0 {
        return Err(RsiDecodeError::MissingField {
            field: fields[missing.trailing_zeros() as usize],
        });
    }
    Ok(())
}

/// Mark element bit `bit` as seen; error on the second occurrence.
pub(crate) fn mark_once(
    seen: &mut u32,
    bit: u32,
    field: &'static str,
) -> Result<(), RsiDecodeError> {
    if *seen & (1 << bit) != 0 {
        return Err(RsiDecodeError::DuplicateField { field });
    }
    *seen |= 1 << bit;
    Ok(())
}

//! What the open-source ROS RSI drivers demand of a robot's `<Rob>` datagram, as an
//! independent check (its own small tokenizer, not [`crate::rsi`]'s decoder), so a test can
//! hold our plant's datagrams against the drivers it must serve:
//!
//! - ROS-Industrial `kuka_rsi_hw_interface` and kroshu `kuka_drivers` (`rsi_state.h(pp)`,
//!   TinyXML): read `RIst`, `RSol`, `AIPos`, `ASPos` (X..C / A1..A6 each) and the text of
//!   `IPOC`, dereferencing each element unchecked: a missing one is a segmentation fault;
//!   1024-byte receive buffers.
//! - FZI `kuka_rsi_driver` (`rsi_parser.cpp`, expat, US-ASCII): throws on an attribute of
//!   `AIPos`/`ASPos` other than A1..A6, of `RIst`/`RSol` other than X Y Z A B C, on a `Delay`
//!   with anything but one `D`; numbers through `std::from_chars` (no `+`, no `inf`/`nan`);
//!   character data copied into a 64-byte buffer; a 1024-byte parse buffer.
//!
//! The rules below are the union: every element those drivers know carries only the
//! attributes they accept, no value or text run is longer than 64 characters, the datagram is
//! ASCII and at most [`DRIVER_BUFFER`] bytes, and `RSol`, `RIst`, `AIPos`, `ASPos`, `Delay`,
//! `IPOC` are present.

/// Receive and parse buffer of the drivers, bytes.
pub const DRIVER_BUFFER: usize = 1024;

/// Longest attribute value or text run the drivers copy, characters.
pub const DRIVER_VALUE_MAX: usize = 64;

/// Elements the drivers (or a KRC configuration they ship) know, with the attributes allowed.
const KNOWN: [(&str, &[&str]); 12] = [
    ("RIst", &["X", "Y", "Z", "A", "B", "C"]),
    ("RSol", &["X", "Y", "Z", "A", "B", "C"]),
    ("AIPos", &["A1", "A2", "A3", "A4", "A5", "A6"]),
    ("ASPos", &["A1", "A2", "A3", "A4", "A5", "A6"]),
    ("MACur", &["A1", "A2", "A3", "A4", "A5", "A6"]),
    ("EIPos", &["E1", "E2", "E3", "E4", "E5", "E6"]),
    ("ESPos", &["E1", "E2", "E3", "E4", "E5", "E6"]),
    ("MECur", &["E1", "E2", "E3", "E4", "E5", "E6"]),
    ("Delay", &["D"]),
    (
        "Tech",
        &[
            "C11", "C12", "C13", "C14", "C15", "C16", "C17", "C18", "C19", "C110",
        ],
    ),
    ("DiL", &[]),
    ("IPOC", &[]),
];

/// Elements whose absence crashes or breaks a driver.
const REQUIRED: [&str; 6] = ["RIst", "RSol", "AIPos", "ASPos", "Delay", "IPOC"];

/// What [`check_rob`] found in an accepted datagram.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DriverView {
    /// The `IPOC` text as a number (what drivers echo).
    pub ipoc: u64,
    /// `AIPos` A1..A6 as parsed, deg.
    pub aipos: [f64; 6],
    /// The `S` of our `Stat` extension element, if present.
    pub stat: Option<u64>,
}

/// A number as `std::from_chars` reads it: optional `-`, digits, optional fraction, optional
/// exponent; nothing else (no `+`, no `inf`, no `nan`, no spaces).
fn from_chars_number(text: &str) -> Option<f64> {
    let body = text.strip_prefix('-').unwrap_or(text);
    let first = body.chars().next()?;
    if !(first.is_ascii_digit() || first == '.') {
        return None;
    }
    if !body
        .chars()
        .all(|c| c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '-'))
    {
        return None;
    }
    text.parse().ok()
}

/// Check one `<Rob>` datagram against the drivers' rules; the error says which rule broke.
pub fn check_rob(bytes: &[u8]) -> Result<DriverView, String> {
    if bytes.len() > DRIVER_BUFFER {
        return Err(format!(
            "{} bytes: longer than the drivers' {DRIVER_BUFFER}-byte buffers",
            bytes.len()
        ));
    }
    if !bytes.is_ascii() {
        return Err("not US-ASCII".into());
    }
    let text = std::str::from_utf8(bytes).map_err(|e| e.to_string())?;
    let mut view = DriverView::default();
    let mut seen: Vec<&str> = Vec::new();
    let mut depth = 0usize;
    let mut open: Option<&str> = None;
    let mut rest = text.trim();
    if rest.starts_with("<?") {
        return Err("XML declaration: a KRC sends none".into());
    }
    while !rest.is_empty() {
        let Some(lt) = rest.find('<') else {
            return Err(format!("text after the root: {rest:?}"));
        };
        let run = rest[..lt].trim();
        if !run.is_empty() {
            if run.len() > DRIVER_VALUE_MAX {
                return Err(format!("text run of {} characters: {run:?}", run.len()));
            }
            match open {
                Some("IPOC") => {
                    view.ipoc = run
                        .parse()
                        .map_err(|_| format!("IPOC text {run:?} is not a whole number"))?;
                }
                Some("DiL") => {
                    run.parse::<u64>()
                        .map_err(|_| format!("DiL text {run:?} is not a whole number"))?;
                }
                other => return Err(format!("text {run:?} inside {other:?}")),
            }
        }
        let Some(gt) = rest[lt..].find('>') else {
            return Err("unterminated tag".into());
        };
        let tag = &rest[lt + 1..lt + gt];
        rest = &rest[lt + gt + 1..];
        if let Some(name) = tag.strip_prefix('/') {
            if open != Some(name.trim()) && depth != 1 {
                return Err(format!("unexpected end tag </{name}>"));
            }
            depth -= 1;
            open = None;
            continue;
        }
        let empty = tag.ends_with('/');
        let tag = tag.trim_end_matches('/');
        let mut parts = tag.splitn(2, char::is_whitespace);
        let name = parts.next().unwrap_or_default();
        let attributes = parse_attributes(parts.next().unwrap_or_default())?;
        depth += 1;
        if depth == 1 {
            if name != "Rob" {
                return Err(format!("root <{name}>, not <Rob>"));
            }
            if empty {
                return Err("empty root".into());
            }
            continue;
        }
        if depth > 2 {
            return Err(format!("<{name}> nested inside <{}>", open.unwrap_or("?")));
        }
        if seen.contains(&name) {
            return Err(format!("<{name}> twice"));
        }
        seen.push(name);
        if let Some((_, allowed)) = KNOWN.iter().find(|(n, _)| *n == name) {
            for (attribute, value) in &attributes {
                if !allowed.contains(attribute) {
                    return Err(format!(
                        "<{name}> carries {attribute}, which drivers reject"
                    ));
                }
                if from_chars_number(value).is_none() {
                    return Err(format!("{name}.{attribute}={value:?} is not a number"));
                }
            }
            if name == "AIPos" {
                for (attribute, value) in &attributes {
                    let k = usize::from(attribute.as_bytes()[1] - b'1');
                    view.aipos[k] = from_chars_number(value).unwrap_or_default();
                }
            }
            if name == "Delay" && attributes.len() != 1 {
                return Err("Delay must carry exactly D".into());
            }
        } else if name == "Stat" {
            let s = attributes
                .iter()
                .find(|(a, _)| *a == "S")
                .and_then(|(_, v)| v.parse().ok());
            view.stat = s;
        }
        if empty {
            depth -= 1;
        } else {
            open = Some(name);
        }
    }
    if depth != 0 {
        return Err("root not closed".into());
    }
    for r in REQUIRED {
        if !seen.contains(&r) {
            return Err(format!("no <{r}>: kuka_rsi_hw_interface dereferences it"));
        }
    }
    Ok(view)
}

/// `a="v" b='w'` into pairs; every value at most [`DRIVER_VALUE_MAX`] characters.
fn parse_attributes(text: &str) -> Result<Vec<(&str, &str)>, String> {
    let mut out = Vec::new();
    let mut rest = text.trim();
    while !rest.is_empty() {
        let eq = rest
            .find('=')
            .ok_or_else(|| format!("attribute without value: {rest:?}"))?;
        let name = rest[..eq].trim();
        let after = rest[eq + 1..].trim_start();
        let quote = after
            .chars()
            .next()
            .filter(|c| *c == '"' || *c == '\'')
            .ok_or_else(|| format!("unquoted value of {name}"))?;
        let close = after[1..]
            .find(quote)
            .ok_or_else(|| format!("unterminated value of {name}"))?;
        let value = &after[1..1 + close];
        if value.len() > DRIVER_VALUE_MAX {
            return Err(format!("{name} value of {} characters", value.len()));
        }
        out.push((name, value));
        rest = after[close + 2..].trim_start();
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = "<Rob Type=\"KUKA\"><RIst X=\"1\" Y=\"0\" Z=\"0\" A=\"0\" B=\"0\" C=\"0\"/>\
<RSol X=\"1\" Y=\"0\" Z=\"0\" A=\"0\" B=\"0\" C=\"0\"/><AIPos A1=\"1.5\" A2=\"0\" A3=\"0\" \
A4=\"0\" A5=\"0\" A6=\"-2\"/><ASPos A1=\"0\" A2=\"0\" A3=\"0\" A4=\"0\" A5=\"0\" A6=\"0\"/>\
<Delay D=\"0\"/><DiL>0</DiL><Stat S=\"2\"/><IPOC>36</IPOC></Rob>";

    #[test]
    fn accepts_a_datagram_that_keeps_the_rules() {
        let v = check_rob(GOOD.as_bytes()).unwrap();
        assert_eq!(v.ipoc, 36);
        assert_eq!(v.aipos, [1.5, 0.0, 0.0, 0.0, 0.0, -2.0]);
        assert_eq!(v.stat, Some(2));
    }

    #[test]
    fn rejects_each_broken_rule() {
        let cases = [
            (GOOD.replace("<RSol", "<RSolX"), "no <RSol>"),
            (
                GOOD.replace("A1=\"1.5\"", "A1=\"1.5\" fx=\"1\""),
                "carries fx",
            ),
            (GOOD.replace("D=\"0\"", "D=\"0\" L=\"1\""), "carries L"),
            (GOOD.replace("A6=\"-2\"", "A6=\"+2\""), "not a number"),
            (
                GOOD.replace("<IPOC>36", &format!("<IPOC>{}", "1".repeat(65))),
                "text run",
            ),
            (GOOD.replace("<DiL>0", "<DiL>x"), "DiL text"),
            (format!("<?xml version=\"1.0\"?>{GOOD}"), "declaration"),
            (
                GOOD.replace("</Rob>", &" ".repeat(1100)) + "</Rob>",
                "buffers",
            ),
        ];
        for (text, want) in cases {
            let e = check_rob(text.as_bytes()).unwrap_err();
            assert!(e.contains(want), "{want}: got {e}");
        }
    }
}

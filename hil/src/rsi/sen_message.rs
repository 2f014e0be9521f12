//! The MPMCA → plant message `<Sen Type="ImFree">`: encoder and decoder.
//!
//! Canonical form: `<Sen Type="ImFree"><AK A1..A6/><EK E1 E2/>[<Vel A1..A6 E1 E2/>]`
//! `[<Acc A1..A6 E1 E2/>][<Stop>1</Stop>]<IPOC>n</IPOC></Sen>` (docs/protocol.md).

use super::axis_map::{from_wire, to_wire, EXTERNAL_AXES, ROBOT_AXES};
use super::codec_error::{RsiDecodeError, RsiEncodeError};
use super::correction::Correction;
use super::document;
use super::element_fields::{field_names, mark_once, read_attributes};
use super::rsi_limits::RsiLimits;
use super::wire_number::{parse_wire_u64, ByteWriter};
use super::xml_scanner::XmlEvent;
use crate::rsi::axis_map::AXIS_COUNT;

/// One `<Sen>` datagram: the controller's reply to the state of cycle `ipoc`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SenMessage {
    /// The `IPOC` of the `<Rob>` message this replies to, echoed unchanged. `0` opens a
    /// session (see [`crate::rsi::RsiServer`]).
    pub ipoc: u64,
    /// Corrections and optional rate set-points, SI units.
    pub correction: Correction,
    /// The sensor asks for a controlled stop (`<Stop>1</Stop>`, the `Stop` input of the RSI
    /// configuration, as ROS drivers send it every cycle, `0` while running). The plant brakes
    /// to rest within its limits and ends the session; the correction of this reply is still
    /// taken. Absent or `0`: no request.
    pub stop: bool,
}

const A_NAMES: [&str; 6] = ["A1", "A2", "A3", "A4", "A5", "A6"];
const AK_FIELDS: [&str; 6] = field_names!("AK"; "A1", "A2", "A3", "A4", "A5", "A6");
const E_NAMES: [&str; 2] = ["E1", "E2"];
const EK_FIELDS: [&str; 2] = field_names!("EK"; "E1", "E2");
/// Attribute names of `Vel`/`Acc` in wire order, matching [`AXIS_ORDER`].
const RATE_NAMES: [&str; 8] = ["A1", "A2", "A3", "A4", "A5", "A6", "E1", "E2"];
/// Axis index of each entry of [`RATE_NAMES`].
const AXIS_ORDER: [usize; 8] = [1, 2, 3, 4, 5, 6, 0, 7];
const VEL_FIELDS: [&str; 8] = field_names!("Vel"; "A1", "A2", "A3", "A4", "A5", "A6", "E1", "E2");
const ACC_FIELDS: [&str; 8] = field_names!("Acc"; "A1", "A2", "A3", "A4", "A5", "A6", "E1", "E2");

fn write_rates(
    w: &mut ByteWriter<'_>,
    element: &str,
    values: &[f64; AXIS_COUNT],
    fields: &[&'static str; 8],
) -> Result<(), RsiEncodeError> {
    w.put("<")?;
    w.put(element)?;
    for k in 0..8 {
        let axis = AXIS_ORDER[k];
        w.attribute(RATE_NAMES[k], to_wire(axis, values[axis]), fields[k])?;
    }
    w.put("/>")
}

fn rates_from_wire(wire: &[f64; 8]) -> [f64; AXIS_COUNT] {
    let mut out = [0.0; AXIS_COUNT];
    for k in 0..8 {
        let axis = AXIS_ORDER[k];
        out[axis] = from_wire(axis, wire[k]);
    }
    out
}

impl SenMessage {
    /// Encode into `out` in canonical form; returns the length. Never allocates.
    pub fn encode(&self, out: &mut [u8]) -> Result<usize, RsiEncodeError> {
        let c = &self.correction;
        let mut w = ByteWriter::new(out);
        w.put("<Sen Type=\"ImFree\"><AK")?;
        for (k, &(axis, name)) in ROBOT_AXES.iter().enumerate() {
            w.attribute(name, to_wire(axis, c.position[axis]), AK_FIELDS[k])?;
        }
        w.put("/><EK")?;
        for (k, &(axis, name)) in EXTERNAL_AXES.iter().enumerate() {
            w.attribute(name, to_wire(axis, c.position[axis]), EK_FIELDS[k])?;
        }
        w.put("/>")?;
        if let Some(v) = &c.velocity {
            write_rates(&mut w, "Vel", v, &VEL_FIELDS)?;
        }
        if let Some(a) = &c.acceleration {
            write_rates(&mut w, "Acc", a, &ACC_FIELDS)?;
        }
        if self.stop {
            w.put("<Stop>1</Stop>")?;
        }
        w.put("<IPOC>")?;
        w.integer(self.ipoc)?;
        w.put("</IPOC></Sen>")?;
        Ok(w.len())
    }

    /// Decode with the default [`RsiLimits`].
    pub fn decode(bytes: &[u8]) -> Result<Self, RsiDecodeError> {
        Self::decode_with(bytes, &RsiLimits::default())
    }

    /// Decode a `<Sen>` datagram. Required: `AK A1..A6` and `IPOC`. Optional: `EK E1 E2`
    /// (default 0, so a plain six-axis RSI client keeps the rail and the cabin at their start),
    /// `Vel`, `Acc` (all eight attributes each when present), `Stop` (`0`/`1`, also
    /// `false`/`true`; default 0). Unknown elements (`Out`, `Tech`, ...), unknown attributes,
    /// an XML declaration and whitespace are skipped; the `Type` (or `TYPE`) attribute of the
    /// root is not checked (drivers send `ImFree`, `KROSHU`, `KukaRsiDriver`, ...). Never
    /// panics, never allocates.
    pub fn decode_with(bytes: &[u8], limits: &RsiLimits) -> Result<Self, RsiDecodeError> {
        let mut scanner = document::open(bytes, limits, "Sen")?;
        let mut seen = 0u32;
        let mut ak = [0.0; 6];
        let mut ek = [0.0; 2];
        let mut vel = [0.0; 8];
        let mut acc = [0.0; 8];
        let mut in_ipoc = false;
        let mut in_stop = false;
        let mut stop = false;
        let mut ipoc: Option<u64> = None;
        while let Some(event) = scanner.next_event()? {
            match event {
                XmlEvent::Start(tag) if tag.depth == 2 => match tag.name {
                    "AK" => {
                        mark_once(&mut seen, 0, "AK")?;
                        read_attributes(scanner.attributes(), &A_NAMES, &AK_FIELDS, 0x3f, &mut ak)?;
                    }
                    "EK" => {
                        mark_once(&mut seen, 1, "EK")?;
                        read_attributes(scanner.attributes(), &E_NAMES, &EK_FIELDS, 0x3, &mut ek)?;
                    }
                    "Vel" => {
                        mark_once(&mut seen, 2, "Vel")?;
                        read_attributes(
                            scanner.attributes(),
                            &RATE_NAMES,
                            &VEL_FIELDS,
                            0xff,
                            &mut vel,
                        )?;
                    }
                    "Acc" => {
                        mark_once(&mut seen, 3, "Acc")?;
                        read_attributes(
                            scanner.attributes(),
                            &RATE_NAMES,
                            &ACC_FIELDS,
                            0xff,
                            &mut acc,
                        )?;
                    }
                    "IPOC" => {
                        mark_once(&mut seen, 4, "IPOC")?;
                        in_ipoc = true;
                    }
                    "Stop" => {
                        mark_once(&mut seen, 5, "Stop")?;
                        in_stop = true;
                    }
                    _ => {}
                },
                XmlEvent::Text { text, depth: 2 } if in_ipoc => {
                    ipoc = Some(parse_wire_u64(text, "IPOC")?);
                }
                XmlEvent::Text { text, depth: 2 } if in_stop => {
                    stop = parse_stop(text)?;
                }
                XmlEvent::End { depth: 2 } => {
                    in_ipoc = false;
                    in_stop = false;
                }
                _ => {}
            }
        }
        if seen & 1 == 0 {
            return Err(RsiDecodeError::MissingField { field: "AK" });
        }
        let ipoc = ipoc.ok_or(RsiDecodeError::MissingField { field: "IPOC" })?;
        let mut correction = Correction::default();
        for (k, &(axis, _)) in ROBOT_AXES.iter().enumerate() {
            correction.position[axis] = from_wire(axis, ak[k]);
        }
        for (k, &(axis, _)) in EXTERNAL_AXES.iter().enumerate() {
            correction.position[axis] = from_wire(axis, ek[k]);
        }
        if seen & (1 << 2) != 0 {
            correction.velocity = Some(rates_from_wire(&vel));
        }
        if seen & (1 << 3) != 0 {
            correction.acceleration = Some(rates_from_wire(&acc));
        }
        Ok(SenMessage {
            ipoc,
            correction,
            stop,
        })
    }
}

/// The text of `<Stop>`: an RSI `BOOL` input, `0`/`1` as drivers send it (`false`/`true`
/// accepted in any case).
fn parse_stop(text: &str) -> Result<bool, RsiDecodeError> {
    match text {
        "0" => Ok(false),
        "1" => Ok(true),
        t if t.eq_ignore_ascii_case("false") => Ok(false),
        t if t.eq_ignore_ascii_case("true") => Ok(true),
        _ => Err(RsiDecodeError::OutOfRange { field: "Stop" }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decodes_a_plain_six_axis_reply_like_kuka_rsi_drivers_send() {
        // Shaped like the replies of open-source RSI drivers: AK with six-decimal values only.
        let xml = b"<Sen Type=\"ImFree\"><AK A1=\"0.100000\" A2=\"-0.050000\" A3=\"0.000000\" \
A4=\"0.000000\" A5=\"0.000000\" A6=\"1.000000\" /><IPOC>4208163</IPOC></Sen>";
        let m = SenMessage::decode(xml).unwrap();
        assert_eq!(m.ipoc, 4208163);
        assert_eq!(m.correction.position[1], 0.1f64.to_radians());
        assert_eq!(m.correction.position[6], 1.0f64.to_radians());
        assert_eq!(m.correction.position[0], 0.0);
        assert_eq!(m.correction.velocity, None);
    }

    #[test]
    fn round_trips_rates_in_axis_order() {
        // Rail velocity 0.5 m/s goes out as E1="500" (mm/s) and comes back as 0.5.
        let mut c = Correction::default();
        c.position[0] = 0.25;
        let mut v = [0.0; 8];
        v[0] = 0.5;
        v[7] = 0.1;
        c.velocity = Some(v);
        let m = SenMessage {
            ipoc: 36,
            correction: c,
            stop: false,
        };
        let mut buf = [0u8; 4096];
        let n = m.encode(&mut buf).unwrap();
        let text = std::str::from_utf8(&buf[..n]).unwrap();
        assert!(text.contains("<EK E1=\"250\" E2=\"0\"/>"), "{text}");
        assert!(text.contains("E1=\"500\""), "{text}");
        let back = SenMessage::decode(&buf[..n]).unwrap();
        assert_eq!(back.correction.velocity.unwrap()[0], 0.5);
        assert!((back.correction.velocity.unwrap()[7] - 0.1).abs() < 1e-15);
        assert_eq!(back.correction.position[0], 0.25);
    }
}

//! The C3D reader on files built byte by byte (tests/c3d_build): every processor format (Intel,
//! DEC, MIPS) with integer and real data gives the values written; analog scale, offset and
//! general scale, unsigned analog integers, residuals and camera bytes, invalid points as gaps;
//! bad files (truncated anywhere, wrong counts, unknown units, NaN samples, a bad processor or
//! element type) are errors naming the file and where, never panics.

mod c3d_build;

use c3d_build::{Build, Data};
use sinew_input::c3d::Processor;
use sinew_input::{C3dError, C3dFile};

const PROCESSORS: [Processor; 3] = [Processor::Intel, Processor::Dec, Processor::Mips];

fn read(build: &Build) -> Result<C3dFile, C3dError> {
    C3dFile::parse(&build.bytes(), "built.c3d")
}

#[test]
fn every_processor_and_data_kind_reads_what_was_written() {
    for processor in PROCESSORS {
        for reals in [false, true] {
            let build = Build::new(processor, reals);
            let c3d = read(&build).unwrap_or_else(|e| panic!("{processor:?} reals={reals}: {e}"));
            let what = format!("{processor:?} reals={reals}");
            assert_eq!(c3d.processor, processor, "{what}");
            assert_eq!(c3d.reals, reals, "{what}");
            assert_eq!(c3d.markers, ["R.Shoulder", "R.Elbow", "R.Wrist"], "{what}");
            assert_eq!((c3d.point_rate, c3d.analog_rate, c3d.analog_per_frame), (50.0, 200.0, 4), "{what}");
            assert_eq!(c3d.positions.len(), 5, "{what}");
            assert!(c3d.warnings.is_empty(), "{what}: {:?}", c3d.warnings);
            for (f, frame) in c3d.positions.iter().enumerate() {
                for (p, position) in frame.iter().enumerate() {
                    // Every written value is a multiple of the scale 0.125 mm: exact in both kinds.
                    let expected = (build.point)(f, p).map(|xyz| xyz.map(|v| f64::from(v) / 1000.0));
                    assert_eq!(*position, expected, "{what} frame {f} point {p}");
                    // Residual byte 3 x |scale| 0.125 mm.
                    assert_eq!(c3d.residuals[f][p], expected.map(|_| 3.0 * 0.125 / 1000.0), "{what} frame {f} point {p}");
                }
            }
            assert_eq!(c3d.gaps, [0, 1, 0], "{what}");
            let labels: Vec<&str> = c3d.analog.iter().map(|c| c.label.as_str()).collect();
            assert_eq!(labels, ["EMG1", "Fz"], "{what}");
            assert_eq!(c3d.analog[1].unit, "N", "{what}");
            for (c, channel) in c3d.analog.iter().enumerate() {
                assert_eq!(channel.samples.len(), 20, "{what}");
                let (scale, offset) = (build.channels[c].1, build.channels[c].2);
                for (k, &sample) in channel.samples.iter().enumerate() {
                    let raw = f64::from((build.raw)(k / 4, k % 4, c));
                    let expected = (raw - f64::from(offset)) * f64::from(scale) * f64::from(build.gen_scale);
                    assert_eq!(sample, expected, "{what} channel {c} sample {k}");
                }
            }
            // Frames from 1: frame k at (k) / 50 s.
            let trc = c3d.to_trc();
            assert_eq!(trc.frame_numbers, [1, 2, 3, 4, 5], "{what}");
            assert_eq!(trc.times[2], 2.0 / 50.0, "{what}");
        }
    }
}

#[test]
fn unsigned_analog_integers_and_their_offsets() {
    let mut build = Build::new(Processor::Intel, false);
    build.unsigned = true;
    build.channels = vec![("EMG1".into(), 1.0, 2048u16 as i16, "V".into()), ("EMG2".into(), 1.0, 40000u16 as i16, "V".into())];
    build.gen_scale = 1.0;
    build.raw = |f, s, c| if c == 0 { 4095.0 - (4 * f + s) as f32 } else { 40000.0 + (4 * f + s) as f32 };
    let c3d = read(&build).unwrap();
    assert_eq!(c3d.analog[0].samples[0], 2047.0);
    assert_eq!(c3d.analog[0].samples[19], 2028.0);
    assert_eq!(c3d.analog[1].samples[19], 19.0);
}

#[test]
fn centimetres_and_metres_are_read_into_metres() {
    for (units, per_metre) in [("cm", 100.0), ("m", 1.0), ("MM", 1000.0)] {
        let mut build = Build::new(Processor::Intel, true);
        build.units = units.into();
        let c3d = read(&build).unwrap();
        assert_eq!(c3d.positions[0][0], Some([0.0, -16.0 / per_metre, 1000.0 / per_metre]), "{units}");
    }
}

fn error_text(build: &Build) -> String {
    match read(build) {
        Ok(_) => panic!("read a bad file"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn unknown_units_wrong_counts_and_nan_samples_name_where() {
    let mut build = Build::new(Processor::Intel, true);
    build.units = "inch".into();
    assert_eq!(error_text(&build), "built.c3d: parameter POINT:UNITS: `inch`: expected mm, cm or m");

    let mut build = Build::new(Processor::Intel, true);
    build.raw = |f, s, c| if f == 3 && s == 2 && c == 1 { f32::NAN } else { 1.0 };
    let text = error_text(&build);
    assert!(text.starts_with("built.c3d: frame 4 (byte "), "{text}");
    assert!(text.ends_with("analog channel 2 (Fz), sub-frame 3: NaN is not a finite sample"), "{text}");

    let mut build = Build::new(Processor::Dec, false);
    build.extra.push(("POINT".into(), "USED".into(), Data::Ints(vec![4])));
    assert_eq!(error_text(&build), "built.c3d: parameter POINT:USED: 4 points, the header 3");

    let mut build = Build::new(Processor::Mips, false);
    build.extra.push(("ANALOG".into(), "SCALE".into(), Data::Reals(vec![1.0])));
    assert_eq!(error_text(&build), "built.c3d: parameter ANALOG:SCALE: 1 values for 2 channels (ANALOG:USED)");

    let mut bytes = Build::new(Processor::Intel, false).bytes();
    // The header's analog values a frame (word 3): 4 sub-frames x 2 channels, made 7.
    bytes[4] = 7;
    let text = C3dFile::parse(&bytes, "built.c3d").unwrap_err().to_string();
    assert_eq!(text, "built.c3d: parameter ANALOG:USED: 2 channels do not divide the header's 7 analog values a frame");
}

#[test]
fn truncated_anywhere_is_an_error_never_a_panic() {
    for processor in PROCESSORS {
        for reals in [false, true] {
            let bytes = Build::new(processor, reals).bytes();
            let whole = C3dFile::parse(&bytes, "built.c3d").unwrap();
            for length in 0..bytes.len() {
                match C3dFile::parse(&bytes[..length], "built.c3d") {
                    // Cut in the parameter section's padding or mid-way through a padding block.
                    Ok(c3d) => assert_eq!(c3d.positions, whole.positions, "{processor:?} {reals} cut at {length}"),
                    Err(e) => {
                        let text = e.to_string();
                        assert!(text.starts_with("built.c3d: "), "{text}");
                    }
                }
            }
            let text = C3dFile::parse(&bytes[..bytes.len() - 1], "built.c3d").unwrap_err().to_string();
            assert!(text.contains("frame 5 (byte") && text.contains("ends inside frame 5 of 5") && text.contains("truncated"), "{text}");
        }
    }
}

#[test]
fn bad_processor_element_type_and_header() {
    let mut bytes = Build::new(Processor::Intel, true).bytes();
    bytes[512 + 3] = 87;
    assert_eq!(C3dFile::parse(&bytes, "x.c3d").unwrap_err().to_string(), "x.c3d: byte 515: processor type 87: expected 84 (Intel), 85 (DEC) or 86 (MIPS)");
    let mut bytes = Build::new(Processor::Intel, true).bytes();
    bytes[1] = 0x51;
    assert_eq!(C3dFile::parse(&bytes, "x.c3d").unwrap_err().to_string(), "x.c3d: byte 1: 0x51: a C3D file's second byte is 0x50");
    // The first parameter record (POINT:USED, after two groups of 3 + 5 and 3 + 6 bytes + 3):
    // its element type 2 made 3.
    let mut bytes = Build::new(Processor::Intel, true).bytes();
    let at = 516 + (2 + 5 + 3) + (2 + 6 + 3);
    assert_eq!(&bytes[at + 2..at + 6], b"USED");
    bytes[at + 2 + 4 + 2] = 3;
    assert_eq!(
        C3dFile::parse(&bytes, "x.c3d").unwrap_err().to_string(),
        format!("x.c3d: byte {}: parameter USED: element type 3 (expected -1, 1, 2 or 4)", at + 8)
    );
    assert!(C3dFile::parse(&[0x02, 0x50], "x.c3d").unwrap_err().to_string().contains("shorter than a C3D header"));
    // Group id -128 (the C3D fuzz target's first find: negating it overflowed): POINT's
    // parameters are then of no named group, ignored with a warning, and the file still reads.
    let mut bytes = Build::new(Processor::Intel, true).bytes();
    assert_eq!(&bytes[518..523], b"POINT");
    bytes[517] = 0x80;
    let c3d = C3dFile::parse(&bytes, "x.c3d").unwrap();
    assert!(c3d.warnings.iter().any(|w| w.contains("parameter USED of group id 1, which the file does not name")), "{:?}", c3d.warnings);
    assert_eq!(c3d.markers, ["point_1", "point_2", "point_3"]);
}

#[test]
fn a_missing_file_names_itself() {
    let text = C3dFile::read("no/such/trial.c3d").unwrap_err().to_string();
    assert!(text.starts_with("no/such/trial.c3d: "), "{text}");
}

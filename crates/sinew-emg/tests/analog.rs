//! Analog CSV exports read into channels: the three layouts on small files written out here,
//! and bad files named by line and column.

use sinew_emg::{AnalogError, AnalogLayout, AnalogRecording};

fn parse(text: &str) -> Result<AnalogRecording, AnalogError> {
    AnalogRecording::parse(text, "trial.csv")
}

/// The (line, column) of a format error.
fn place(text: &str) -> (usize, Option<usize>, String) {
    match parse(text) {
        Err(AnalogError::Format { line, column, message, .. }) => (line, column, message),
        other => panic!("expected a format error, got {other:?}"),
    }
}

#[test]
fn plain_csv_with_units_in_the_labels() {
    let text = "# exported by hand\ntime (s),EMG1 (mV),\"Biceps, long (uV)\"\n0.000,0.1,1\n0.001,-0.2,2\n0.002,0.3,3\n0.003,0.0,4\n";
    let rec = parse(text).unwrap();
    assert_eq!(rec.layout, AnalogLayout::Plain);
    assert_eq!(rec.channels.len(), 2);
    let emg1 = rec.channel("EMG1").unwrap();
    assert_eq!(emg1.unit.as_deref(), Some("mV"));
    // 3 ms over 3 periods: 1000 Hz (to the rounding of the times' decimal digits).
    assert!((emg1.rate - 1000.0).abs() < 1e-9 && emg1.start == 0.0, "{} {}", emg1.rate, emg1.start);
    assert_eq!(emg1.samples, [0.1, -0.2, 0.3, 0.0]);
    // A quoted label holding the delimiter; matched ignoring case.
    assert_eq!(rec.channel("biceps, LONG").unwrap().samples, [1.0, 2.0, 3.0, 4.0]);
    assert!(rec.warnings.is_empty(), "{:?}", rec.warnings);
    // Tab-separated, and a unit that is not a voltage: read, with a warning naming the place.
    let rec = parse("time\tforce (N)\n0\t1\n0.5\t2\n1.0\t3\n").unwrap();
    assert!((rec.channels[0].rate - 2.0).abs() < 1e-12);
    assert_eq!(rec.warnings.len(), 1);
    assert!(rec.warnings[0].starts_with("trial.csv:1:2:"), "{}", rec.warnings[0]);
}

/// EMGworks: each channel after its own `X[s]` column; the accelerometer at a quarter of the
/// EMG's rate ends early, its cells left empty.
#[test]
fn delsys_channels_each_with_its_time_column() {
    let text = "Application,EMGworks\nDate,2024-01-01\n\nX[s],R BICEPS: EMG 1,X[s],R BICEPS: ACC X\n\
                0.0000,1,0.0000,10\n0.0005,2,0.0020,11\n0.0010,3,,\n0.0015,4,,\n0.0020,5,,\n";
    let rec = parse(text).unwrap();
    assert_eq!(rec.layout, AnalogLayout::Delsys);
    let emg = rec.channel("R BICEPS: EMG 1").unwrap();
    assert!((emg.rate - 2000.0).abs() < 1e-6 && emg.samples == [1.0, 2.0, 3.0, 4.0, 5.0], "{emg:?}");
    let acc = rec.channel("R BICEPS: ACC X").unwrap();
    assert!((acc.rate - 500.0).abs() < 1e-6 && acc.samples == [10.0, 11.0], "{acc:?}");
    // The same in a decimal-comma locale: semicolons between cells, commas in the numbers.
    let dutch = text.replace(',', ";").replace("0.00", "0,00");
    let rec = parse(&dutch).unwrap();
    assert_eq!(rec.channel("R BICEPS: EMG 1").unwrap().samples, emg.samples);
    assert!((rec.channel("R BICEPS: EMG 1").unwrap().rate - 2000.0).abs() < 1e-6);
}

/// Vicon Nexus: 1000 Hz analog, 10 sub frames a frame (a 100 Hz camera), the trial's first
/// frame 3: the first sample is at (3 − 1) / 100 + 4 / 1000 = 0.024 s.
#[test]
fn vicon_nexus_devices_section() {
    let mut text = String::from("Devices\n1000\n,,Delsys Trigno EMG,\nFrame,Sub Frame,EMG1,EMG2\n,,V,V\n");
    let mut sample = 0;
    for frame in 3..5 {
        for sub in 0..10 {
            if frame == 3 && sub < 4 {
                continue;
            }
            text.push_str(&format!("{frame},{sub},{},{}\n", sample as f64 * 0.5, -(sample as f64)));
            sample += 1;
        }
    }
    text.push_str("\nTrajectories\n100\n");
    let rec = parse(&text).unwrap();
    assert_eq!(rec.layout, AnalogLayout::ViconNexus);
    let emg2 = rec.channel("Delsys Trigno EMG/EMG2").unwrap();
    assert_eq!((emg2.rate, emg2.unit.as_deref(), emg2.device.as_deref()), (1000.0, Some("V"), Some("Delsys Trigno EMG")));
    assert!((emg2.start - 0.024).abs() < 1e-15, "{}", emg2.start);
    assert_eq!(emg2.samples.len(), 16);
    assert_eq!(emg2.samples[15], -15.0);
    assert_eq!(rec.channel("EMG1").unwrap().samples[2], 1.0);
}

#[test]
fn bad_files_are_named_by_line_and_column() {
    let head = "time,EMG1,EMG2\n0.000,1,2\n";
    // A cell that is not a number, and one that is NaN: line 3, column 3.
    let (line, column, message) = place(&format!("{head}0.001,1,abc\n"));
    assert_eq!((line, column), (3, Some(3)), "{message}");
    assert!(message.contains("`EMG2`") && message.contains("abc"), "{message}");
    let (line, column, message) = place(&format!("{head}0.001,1,NaN\n"));
    assert_eq!((line, column), (3, Some(3)), "{message}");
    assert!(message.contains("not a finite number"), "{message}");
    // A truncated last row and a row too long.
    assert_eq!(place(&format!("{head}0.001,1\n")).0, 3);
    assert_eq!(place(&format!("{head}0.001,1\n")).1, Some(3));
    assert_eq!(place(&format!("{head}0.001,1,2,9\n")).1, Some(4));
    // A dropped sample (the time jumps a period) and a time going back: the time column.
    let (line, column, message) = place(&format!("{head}0.001,1,2\n0.002,1,2\n0.004,1,2\n0.005,1,2\n"));
    assert_eq!((line, column), (5, Some(1)), "{message}");
    assert!(message.contains("dropped"), "{message}");
    let (line, _, message) = place(&format!("{head}0.001,1,2\n0.001,1,2\n"));
    assert_eq!(line, 4, "{message}");
    // No labels, no samples, an empty file, one sample.
    assert_eq!(place("1,2,3\n4,5,6\n").0, 1);
    assert!(place("time,EMG1\n").2.contains("no samples"));
    assert!(matches!(parse(""), Err(AnalogError::Format { .. })));
    assert!(place("time,EMG1\n0,1\n").2.contains("1 sample"));
    // Delsys: a value after a channel's column ended is a gap.
    let (line, column, message) = place("X[s],EMG1,X[s],ACC\n0,1,0,1\n0.5,1,,\n1.0,1,1.0,2\n");
    assert_eq!((line, column), (4, Some(3)), "{message}");
    assert!(message.contains("gap"), "{message}");
    // Nexus: a sub frame missing, a bad rate, a truncated header.
    let (line, column, message) = place("Devices\n1000\n,,D\nFrame,Sub Frame,EMG1\n,,V\n1,0,1\n1,1,1\n1,2,1\n2,0,1\n2,2,1\n");
    assert_eq!((line, column), (10, Some(1)), "{message}");
    assert_eq!(place("Devices\nfast\n,,D\nFrame,Sub Frame,EMG1\n,,V\n1,0,1\n").0, 2);
    assert_eq!(place("Devices\n1000\n").0, 1);
    // The error's text carries the place as file:line:column.
    let error = parse(&format!("{head}0.001,1,abc\n")).unwrap_err();
    assert!(error.to_string().starts_with("trial.csv:3:3: "), "{error}");
}

#[test]
fn a_missing_file_is_named() {
    let error = AnalogRecording::read("/no/such/emg.csv").unwrap_err();
    assert!(matches!(&error, AnalogError::Io { file, .. } if file == "/no/such/emg.csv"), "{error}");
}

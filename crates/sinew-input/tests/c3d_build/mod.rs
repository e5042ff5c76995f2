//! A small C3D writer for the tests: files of each processor (Intel, DEC, MIPS) and data kind
//! (integers, reals), built byte by byte from C3D's layout, with known values.

use sinew_input::c3d::Processor;

/// A parameter's value.
#[derive(Clone)]
pub enum Data {
    Chars(Vec<String>),
    Ints(Vec<i16>),
    Reals(Vec<f32>),
    /// An extra parameter as written (internal).
    Extra(Box<Data>),
}

/// What a built file holds.
pub struct Build {
    pub processor: Processor,
    pub reals: bool,
    /// POINT:SCALE (and the header's); its sign is set from `reals`.
    pub scale: f32,
    pub rate: f32,
    pub units: String,
    pub markers: Vec<String>,
    pub frames: usize,
    /// (label, ANALOG:SCALE, ANALOG:OFFSET, unit).
    pub channels: Vec<(String, f32, i16, String)>,
    pub sub_frames: usize,
    pub gen_scale: f32,
    pub unsigned: bool,
    /// Marker position in the file's units, `None` for an invalid point.
    pub point: fn(usize, usize) -> Option<[f32; 3]>,
    /// Raw analog value of (frame, sub-frame, channel).
    pub raw: fn(usize, usize, usize) -> f32,
    /// Extra parameters (group, name, data); one named as a built one replaces it.
    pub extra: Vec<(String, String, Data)>,
}

impl Build {
    /// Three markers and two channels over 5 frames, 4 sub-frames.
    pub fn new(processor: Processor, reals: bool) -> Build {
        Build {
            processor,
            reals,
            scale: 0.125,
            rate: 50.0,
            units: "mm".into(),
            markers: vec!["R.Shoulder".into(), "R.Elbow".into(), "R.Wrist".into()],
            frames: 5,
            channels: vec![("EMG1".into(), 0.5, 100, "V".into()), ("Fz".into(), 2.0, -3, "N".into())],
            sub_frames: 4,
            gen_scale: 0.25,
            unsigned: false,
            point: |f, p| if p == 1 && f == 2 { None } else { Some([8.0 * p as f32 + f as f32, -16.0 + 0.5 * f as f32, 1000.0 + p as f32]) },
            raw: |f, s, c| (4 * f + s) as f32 * if c == 0 { 3.0 } else { -2.0 } + 200.0,
            extra: Vec::new(),
        }
    }

    fn i16(&self, v: i16) -> [u8; 2] {
        match self.processor {
            Processor::Mips => v.to_be_bytes(),
            _ => v.to_le_bytes(),
        }
    }

    fn f32(&self, v: f32) -> [u8; 4] {
        match self.processor {
            Processor::Intel => v.to_le_bytes(),
            Processor::Mips => v.to_be_bytes(),
            Processor::Dec => {
                let [c0, c1, c2, c3] = (v * 4.0).to_le_bytes();
                [c2, c3, c0, c1]
            }
        }
    }

    fn parameter(&self, out: &mut Vec<u8>, id: i8, name: &str, data: &Data) {
        let group = if id == 1 { "POINT" } else { "ANALOG" };
        if id <= 2 && !matches!(data, Data::Extra(_)) && self.extra.iter().any(|(g, n, _)| g == group && n == name) {
            return;
        }
        let data = match data {
            Data::Extra(inner) => inner,
            other => other,
        };
        let mut body = Vec::new();
        match data {
            Data::Chars(strings) => {
                let width = strings.iter().map(String::len).max().unwrap_or(0).max(1);
                body.extend([(-1i8) as u8, 2, width as u8, strings.len() as u8]);
                for s in strings {
                    body.extend(format!("{s:width$}").bytes());
                }
            }
            Data::Ints(values) => {
                body.extend([2u8, 1, values.len() as u8]);
                values.iter().for_each(|&v| body.extend(self.i16(v)));
            }
            Data::Reals(values) => {
                body.extend([4u8, 1, values.len() as u8]);
                values.iter().for_each(|&v| body.extend(self.f32(v)));
            }
            Data::Extra(_) => unreachable!("unwrapped above"),
        }
        body.push(0); // no description
        out.extend([name.len() as u8, id as u8]);
        out.extend(name.bytes());
        out.extend(self.i16((body.len() + 2) as i16));
        out.extend(body);
    }

    fn group(&self, out: &mut Vec<u8>, id: i8, name: &str) {
        out.extend([name.len() as u8, (-id) as u8]);
        out.extend(name.bytes());
        out.extend(self.i16(3));
        out.push(0);
    }

    /// The file's bytes.
    pub fn bytes(&self) -> Vec<u8> {
        let scale = if self.reals { -self.scale.abs() } else { self.scale.abs() };
        let mut records = Vec::new();
        self.group(&mut records, 1, "POINT");
        self.group(&mut records, 2, "ANALOG");
        let n = self.markers.len();
        self.parameter(&mut records, 1, "USED", &Data::Ints(vec![n as i16]));
        self.parameter(&mut records, 1, "SCALE", &Data::Reals(vec![scale]));
        self.parameter(&mut records, 1, "RATE", &Data::Reals(vec![self.rate]));
        self.parameter(&mut records, 1, "FRAMES", &Data::Ints(vec![self.frames as i16]));
        self.parameter(&mut records, 1, "UNITS", &Data::Chars(vec![self.units.clone()]));
        self.parameter(&mut records, 1, "LABELS", &Data::Chars(self.markers.clone()));
        let c = self.channels.len();
        self.parameter(&mut records, 2, "USED", &Data::Ints(vec![c as i16]));
        self.parameter(&mut records, 2, "RATE", &Data::Reals(vec![self.rate * self.sub_frames as f32]));
        self.parameter(&mut records, 2, "GEN_SCALE", &Data::Reals(vec![self.gen_scale]));
        self.parameter(&mut records, 2, "SCALE", &Data::Reals(self.channels.iter().map(|ch| ch.1).collect()));
        self.parameter(&mut records, 2, "OFFSET", &Data::Ints(self.channels.iter().map(|ch| ch.2).collect()));
        self.parameter(&mut records, 2, "LABELS", &Data::Chars(self.channels.iter().map(|ch| ch.0.clone()).collect()));
        self.parameter(&mut records, 2, "UNITS", &Data::Chars(self.channels.iter().map(|ch| ch.3.clone()).collect()));
        let format = if self.unsigned { "UNSIGNED" } else { "SIGNED" };
        self.parameter(&mut records, 2, "FORMAT", &Data::Chars(vec![format.into()]));
        let mut group_ids = vec![("POINT".to_string(), 1i8), ("ANALOG".to_string(), 2)];
        for (group, name, data) in &self.extra {
            let id = match group_ids.iter().find(|(g, _)| g == group) {
                Some((_, id)) => *id,
                None => {
                    let id = group_ids.len() as i8 + 1;
                    self.group(&mut records, id, group);
                    group_ids.push((group.clone(), id));
                    id
                }
            };
            self.parameter(&mut records, id, name, &Data::Extra(Box::new(data.clone())));
        }
        records.extend([0, 0]);
        let parameter_blocks = (4 + records.len()).div_ceil(512);
        let data_start = 2 + parameter_blocks;
        let mut file = vec![0u8; 512];
        file[0] = 2;
        file[1] = 0x50;
        let mut word = |k: usize, bytes: &[u8]| file[2 * k - 2..2 * k - 2 + bytes.len()].copy_from_slice(bytes);
        word(2, &self.i16(n as i16));
        word(3, &self.i16((c * self.sub_frames) as i16));
        word(4, &self.i16(1));
        word(5, &self.i16(self.frames as i16));
        word(7, &self.f32(scale));
        word(9, &self.i16(data_start as i16));
        word(10, &self.i16(self.sub_frames as i16));
        word(11, &self.f32(self.rate));
        file.extend([
            1,
            0x50,
            parameter_blocks as u8,
            83 + [Processor::Intel, Processor::Dec, Processor::Mips].iter().position(|p| *p == self.processor).unwrap() as u8 + 1,
        ]);
        file.extend(records);
        file.resize((data_start - 1) * 512, 0);
        for f in 0..self.frames {
            for p in 0..n {
                match (self.point)(f, p) {
                    Some(xyz) if self.reals => {
                        xyz.iter().for_each(|&v| file.extend(self.f32(v)));
                        // Residual 3 (x scale), seen by cameras 1 and 3: 0x0503.
                        file.extend(self.f32(f32::from(0x0503u16)));
                    }
                    Some(xyz) => {
                        xyz.iter().for_each(|&v| file.extend(self.i16((v / self.scale.abs()).round() as i16)));
                        file.extend(self.i16(0x0503));
                    }
                    None if self.reals => {
                        [0.0, 0.0, 0.0, -1.0].iter().for_each(|&v| file.extend(self.f32(v)));
                    }
                    None => [0, 0, 0, -1].iter().for_each(|&v| file.extend(self.i16(v))),
                }
            }
            for s in 0..self.sub_frames {
                for ch in 0..c {
                    let raw = (self.raw)(f, s, ch);
                    if self.reals {
                        file.extend(self.f32(raw));
                    } else if self.unsigned {
                        file.extend(self.i16(raw as u16 as i16));
                    } else {
                        file.extend(self.i16(raw as i16));
                    }
                }
            }
        }
        file
    }
}

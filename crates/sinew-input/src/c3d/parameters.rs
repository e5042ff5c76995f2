//! A C3D file's parameter section: groups (`POINT`, `ANALOG`, ...) and their parameters, each a
//! scalar or an array of characters, bytes, 16-bit integers or reals.
//!
//! The section starts at the block named by the header's first byte with four bytes (two
//! reserved, the number of blocks, the processor type 83 + [`Processor`]); records follow, each
//! `name length` (signed: negative = locked), `group id` (negative for a group, the group's id for
//! its parameters), the name, a 16-bit offset from that offset's own position to the next record
//! (0 after the last), then for a group its description, and for a parameter its element type
//! (-1 characters, 1 byte, 2 integer, 4 real), dimensions (up to 7, the first fastest), data and
//! description. A record of name length 0 ends the section. Parameters may come before their
//! group. Every read is bounded: a record that runs past the file's end, points backwards or
//! into itself, or declares an unknown type is an error naming its byte offset.

use super::{C3dError, Processor};

/// A parameter's data.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// Characters: the strings of the first dimension's length, trailing blanks trimmed.
    Chars(Vec<String>),
    /// Bytes.
    Bytes(Vec<u8>),
    /// Signed 16-bit integers (some parameters are unsigned: see [`Parameter::unsigned`]).
    Integers(Vec<i16>),
    /// Reals.
    Floats(Vec<f32>),
}

/// One parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    /// Its group's name, upper case.
    pub group: String,
    /// Its name, upper case.
    pub name: String,
    /// Dimensions as written (empty for a scalar; for characters the first is the length).
    pub dimensions: Vec<usize>,
    /// The data.
    pub value: Value,
    /// The description.
    pub description: String,
    /// Byte offset of its record in the file.
    pub offset: usize,
}

impl Parameter {
    /// `GROUP:NAME`.
    pub fn key(&self) -> String {
        format!("{}:{}", self.group, self.name)
    }

    /// The values as numbers (integers read signed; characters give none).
    pub fn numbers(&self) -> Vec<f64> {
        match &self.value {
            Value::Chars(_) => Vec::new(),
            Value::Bytes(b) => b.iter().map(|&v| f64::from(v)).collect(),
            Value::Integers(i) => i.iter().map(|&v| f64::from(v)).collect(),
            Value::Floats(f) => f.iter().map(|&v| f64::from(v)).collect(),
        }
    }

    /// The values as unsigned numbers: 16-bit integers read as 0..65535 (counts such as
    /// `POINT:USED` and `POINT:FRAMES` pass 32767 so).
    pub fn unsigned(&self) -> Vec<f64> {
        match &self.value {
            Value::Integers(i) => i.iter().map(|&v| f64::from(v as u16)).collect(),
            _ => self.numbers(),
        }
    }

    /// The strings (empty for numbers).
    pub fn strings(&self) -> &[String] {
        match &self.value {
            Value::Chars(s) => s,
            _ => &[],
        }
    }
}

/// The parameter section.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameters {
    /// The processor that wrote the file.
    pub processor: Processor,
    /// Every parameter, in the file's order.
    pub parameters: Vec<Parameter>,
}

impl Parameters {
    /// The parameter `group:name` (case-insensitive).
    pub fn get(&self, group: &str, name: &str) -> Option<&Parameter> {
        self.parameters.iter().find(|p| p.group.eq_ignore_ascii_case(group) && p.name.eq_ignore_ascii_case(name))
    }

    /// The strings of `group:name` followed by those of `group:name2`, `group:name3`, ... (how
    /// files with more than 255 labels continue them).
    pub fn strings_continued(&self, group: &str, name: &str) -> Vec<String> {
        self.continued(group, name).flat_map(|p| p.strings().to_vec()).collect()
    }

    /// The numbers of `group:name`, `group:name2`, ... in order.
    pub fn numbers_continued(&self, group: &str, name: &str, unsigned: bool) -> Vec<f64> {
        self.continued(group, name).flat_map(|p| if unsigned { p.unsigned() } else { p.numbers() }).collect()
    }

    fn continued<'a>(&'a self, group: &'a str, name: &'a str) -> impl Iterator<Item = &'a Parameter> + 'a {
        let first = self.get(group, name);
        first.into_iter().chain((2..).map_while(move |k| self.get(group, &format!("{name}{k}"))))
    }

    /// Reads the section that starts at byte `start` of `bytes`; warnings are pushed to `warnings`.
    pub fn parse(bytes: &[u8], start: usize, file: &str, warnings: &mut Vec<String>) -> Result<Parameters, C3dError> {
        let error = |offset: usize, message: String| C3dError::Format { file: file.to_string(), offset, message };
        let take = |at: usize, n: usize, what: &str| -> Result<&[u8], C3dError> {
            bytes.get(at..at.saturating_add(n)).ok_or_else(|| error(at, format!("{what}: {n} byte(s) past the end of the file ({} bytes)", bytes.len())))
        };
        let head = take(start, 4, "the parameter section's first four bytes")?;
        let processor =
            Processor::from_byte(head[3]).ok_or_else(|| error(start + 3, format!("processor type {}: expected 84 (Intel), 85 (DEC) or 86 (MIPS)", head[3])))?;
        let word = |at: usize, what: &str| -> Result<i16, C3dError> {
            let b = take(at, 2, what)?;
            Ok(processor.i16([b[0], b[1]]))
        };
        let mut groups: Vec<(u8, String)> = Vec::new();
        // (group id, parameter), the group's name filled in at the end.
        let mut pending: Vec<(u8, Parameter)> = Vec::new();
        let mut at = start + 4;
        loop {
            let Some(&length) = bytes.get(at) else {
                warnings.push(format!("{file}: byte {at}: the parameter section ends at the file's end without a closing record"));
                break;
            };
            let length = usize::from((length as i8).unsigned_abs());
            if length == 0 {
                break;
            }
            let id = take(at + 1, 1, "a parameter record's group id")?[0] as i8;
            if id == 0 {
                warnings.push(format!("{file}: byte {at}: a parameter record with group id 0 ends the section"));
                break;
            }
            let name = String::from_utf8_lossy(take(at + 2, length, "a parameter record's name")?).trim().to_ascii_uppercase();
            let link_at = at + 2 + length;
            let link = word(link_at, "a parameter record's offset to the next")?;
            let mut cursor = link_at + 2;
            let description = |cursor: usize| -> Result<String, C3dError> {
                let n = usize::from(take(cursor, 1, "a description's length")?[0]);
                Ok(String::from_utf8_lossy(take(cursor + 1, n, "a description")?).trim().to_string())
            };
            if id < 0 {
                // A group's description may be cut by its offset; it is not needed.
                groups.push((id.unsigned_abs(), name));
            } else {
                let kind = take(cursor, 1, "a parameter's element type")?[0] as i8;
                let count = usize::from(take(cursor + 1, 1, "a parameter's dimension count")?[0]);
                if count > 7 {
                    return Err(error(cursor + 1, format!("parameter {name}: {count} dimensions (at most 7)")));
                }
                let dimensions: Vec<usize> = take(cursor + 2, count, "a parameter's dimensions")?.iter().map(|&d| usize::from(d)).collect();
                cursor += 2 + count;
                let elements: usize = dimensions.iter().product();
                let size = match kind {
                    -1 | 1 => 1,
                    2 => 2,
                    4 => 4,
                    other => return Err(error(cursor - 2 - count, format!("parameter {name}: element type {other} (expected -1, 1, 2 or 4)"))),
                };
                let data = take(cursor, elements * size, &format!("parameter {name}'s data"))?;
                let value = match kind {
                    -1 => {
                        let width = dimensions.first().copied().unwrap_or(1).max(1);
                        let text = |chunk: &[u8]| String::from_utf8_lossy(chunk).trim_end_matches(['\0', ' ']).trim().to_string();
                        Value::Chars(data.chunks(width).map(text).collect())
                    }
                    1 => Value::Bytes(data.to_vec()),
                    2 => Value::Integers(data.chunks_exact(2).map(|c| processor.i16([c[0], c[1]])).collect()),
                    _ => Value::Floats(data.chunks_exact(4).map(|c| processor.f32([c[0], c[1], c[2], c[3]])).collect()),
                };
                cursor += elements * size;
                // Some writers cut the description short with the record's offset.
                let description = if link > 0 && cursor >= link_at + link as usize { String::new() } else { description(cursor).unwrap_or_default() };
                pending.push((id.unsigned_abs(), Parameter { group: String::new(), name, dimensions, value, description, offset: at }));
            }
            if link == 0 {
                break;
            }
            if link < 0 {
                return Err(error(link_at, format!("offset to the next parameter record {link}: records go forwards")));
            }
            at = link_at + link as usize;
        }
        let mut parameters = Vec::with_capacity(pending.len());
        for (id, mut parameter) in pending {
            match groups.iter().find(|(g, _)| *g == id) {
                Some((_, group)) => {
                    parameter.group = group.clone();
                    if parameters.iter().any(|p: &Parameter| p.group == parameter.group && p.name == parameter.name) {
                        warnings.push(format!("{file}: byte {}: parameter {} given twice; the first is read", parameter.offset, parameter.key()));
                        continue;
                    }
                    parameters.push(parameter);
                }
                None => warnings
                    .push(format!("{file}: byte {}: parameter {} of group id {id}, which the file does not name; ignored", parameter.offset, parameter.name)),
            }
        }
        Ok(Parameters { processor, parameters })
    }
}

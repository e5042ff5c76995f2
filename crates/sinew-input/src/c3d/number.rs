//! The numbers of a C3D file as its processor wrote them: 16-bit integers and 32-bit floats of
//! Intel (little-endian, IEEE 754), DEC (little-endian integers, VAX F_floating reals) and MIPS/SGI
//! (big-endian, IEEE 754) machines.
//!
//! A VAX F_floating real is stored as two little-endian 16-bit words, the one with the sign and
//! exponent first, and its exponent is biased by 128 with the binary point before the hidden bit:
//! swapping the words gives the IEEE bit pattern of 4x the value, so the value is that float / 4
//! (`0x40 0x41 0x00 0x00` in a DEC file reads 3.0). A DEC exponent of 0 is zero (or the VAX
//! "reserved operand" when the sign is set, read as NaN).

/// The processor that wrote a file: byte 4 of the parameter section (83 + this type).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Processor {
    /// 84: Intel, little-endian integers and IEEE floats.
    Intel,
    /// 85: DEC (VAX, PDP-11), little-endian integers and VAX F_floating reals.
    Dec,
    /// 86: MIPS (SGI), big-endian integers and IEEE floats.
    Mips,
}

impl Processor {
    /// The processor of the parameter section's type byte, if it is one of the three.
    pub fn from_byte(byte: u8) -> Option<Processor> {
        match byte {
            84 => Some(Processor::Intel),
            85 => Some(Processor::Dec),
            86 => Some(Processor::Mips),
            _ => None,
        }
    }

    /// A signed 16-bit integer from two bytes.
    pub fn i16(self, bytes: [u8; 2]) -> i16 {
        match self {
            Processor::Mips => i16::from_be_bytes(bytes),
            _ => i16::from_le_bytes(bytes),
        }
    }

    /// An unsigned 16-bit integer from two bytes.
    pub fn u16(self, bytes: [u8; 2]) -> u16 {
        self.i16(bytes) as u16
    }

    /// A 32-bit real from four bytes.
    pub fn f32(self, bytes: [u8; 4]) -> f32 {
        match self {
            Processor::Intel => f32::from_le_bytes(bytes),
            Processor::Mips => f32::from_be_bytes(bytes),
            Processor::Dec => dec_f32(bytes),
        }
    }
}

/// A VAX F_floating real from its four bytes in file order.
fn dec_f32(bytes: [u8; 4]) -> f32 {
    let [b0, b1, b2, b3] = bytes;
    let exponent = ((b1 & 0x7f) << 1) | (b0 >> 7);
    if exponent == 0 {
        return if b1 & 0x80 != 0 { f32::NAN } else { 0.0 };
    }
    // 4x the value in IEEE; a DEC exponent of 255 (up to 1.7e38) overflows it, so the division
    // is done in f64 and rounded once.
    let four_times = f32::from_le_bytes([b2, b3, b0, b1]);
    if exponent == 255 {
        let mantissa = 1.0 + f64::from(u32::from_le_bytes([b2, b3, b0, 0]) & 0x007f_ffff) / f64::from(1u32 << 23);
        let magnitude = mantissa * 2f64.powi(255 - 128 - 1);
        return if b1 & 0x80 != 0 { -magnitude as f32 } else { magnitude as f32 };
    }
    four_times / 4.0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bytes a DEC machine writes for `value` (the inverse of the reading, for tests).
    fn dec_bytes(value: f32) -> [u8; 4] {
        let [c0, c1, c2, c3] = (value * 4.0).to_le_bytes();
        [c2, c3, c0, c1]
    }

    #[test]
    fn dec_reals_read_as_written() {
        // 0x40 0x41 0x00 0x00: the VAX manual's 3.0 (exponent 130, fraction 0.75 with the bit).
        assert_eq!(Processor::Dec.f32([0x40, 0x41, 0x00, 0x00]), 3.0);
        for value in [1.0f32, -1.0, 0.5, 100.0, -0.01, 0.144_900_29, 2000.0, 1.0e-30, -3.0e30] {
            assert_eq!(Processor::Dec.f32(dec_bytes(value)), value, "{value}");
        }
        assert_eq!(Processor::Dec.f32([0, 0, 0, 0]), 0.0);
        assert!(Processor::Dec.f32([0, 0x80, 0, 0]).is_nan());
        // The largest DEC exponent, beyond IEEE's range of 4x: 2^126 * 1.5.
        assert_eq!(Processor::Dec.f32([0xc0, 0x7f, 0, 0]), 1.5 * 2f32.powi(126));
    }

    #[test]
    fn integers_and_ieee_reals_by_endianness() {
        assert_eq!(Processor::Intel.i16([0xfe, 0xff]), -2);
        assert_eq!(Processor::Dec.i16([0xfe, 0xff]), -2);
        assert_eq!(Processor::Mips.i16([0xff, 0xfe]), -2);
        assert_eq!(Processor::Mips.u16([0xff, 0xfe]), 65534);
        assert_eq!(Processor::Intel.f32(2.5f32.to_le_bytes()), 2.5);
        assert_eq!(Processor::Mips.f32(2.5f32.to_be_bytes()), 2.5);
        assert_eq!(Processor::from_byte(84), Some(Processor::Intel));
        assert_eq!(Processor::from_byte(83), None);
    }
}

//! Samples per pixel (MSAA): the count, its Vulkan flag, its names in the CLI and scene files. Which counts a
//! device offers is `gpu::render::samples`, which knows the attachments' formats.

use std::fmt;
use std::str::FromStr;

use ash::vk;

/// Samples per pixel: 1 (no MSAA) or a power of two up to 64 that the device offers for the target.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
#[serde(into = "u32")]
pub struct Samples(u32);

impl Samples {
    /// One sample per pixel: no multisampling.
    pub const ONE: Self = Self(1);

    /// `count` samples per pixel; an error unless it is a power of two from 1 to 64.
    pub fn new(count: u32) -> Result<Self, String> {
        if count.is_power_of_two() && count <= 64 {
            Ok(Self(count))
        } else {
            Err(format!("{count} samples per pixel: {MSAA_COUNTS}"))
        }
    }

    /// Samples per pixel.
    pub fn count(self) -> u32 {
        self.0
    }

    /// Whether more than one sample is taken (a resolve follows the pass).
    pub fn is_multisampled(self) -> bool {
        self.0 > 1
    }

    /// The Vulkan flag (`TYPE_n` has the raw value n).
    pub fn vk(self) -> vk::SampleCountFlags {
        vk::SampleCountFlags::from_raw(self.0)
    }
}

impl Default for Samples {
    fn default() -> Self {
        Self::ONE
    }
}

impl fmt::Display for Samples {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(&self.0, f)
    }
}

impl FromStr for Samples {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let count: u32 = s.trim().parse().map_err(|_| format!("{s:?} is not a sample count (1, 4, …)"))?;
        Self::new(count)
    }
}

/// Reads a scene file's `msaa = N`: anything but one of the offered powers of two gets the same message as
/// `--msaa`.
impl<'de> serde::Deserialize<'de> for Samples {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Count;
        impl serde::de::Visitor<'_> for Count {
            type Value = Samples;

            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a sample count: 1, 2, 4, 8, 16, 32 or 64 (1 = off)")
            }

            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Samples, E> {
                u64::try_from(v).map_or_else(
                    |_| Err(E::custom(format!("{v} samples per pixel: {MSAA_COUNTS}"))),
                    |v| self.visit_u64(v),
                )
            }

            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Samples, E> {
                let count = u32::try_from(v).map_err(|_| E::custom(format!("{v} samples per pixel: {MSAA_COUNTS}")))?;
                Samples::new(count).map_err(E::custom)
            }
        }
        deserializer.deserialize_u32(Count)
    }
}

const MSAA_COUNTS: &str = "MSAA takes 1, 2, 4, 8, 16, 32 or 64 (1 = off)";

impl TryFrom<u32> for Samples {
    type Error = String;

    fn try_from(count: u32) -> Result<Self, String> {
        Self::new(count)
    }
}

impl From<Samples> for u32 {
    fn from(s: Samples) -> u32 {
        s.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn powers_of_two_up_to_64_only() {
        for n in [1, 2, 4, 8, 16, 32, 64] {
            assert_eq!(Samples::new(n).unwrap().vk().as_raw(), n);
        }
        for n in [0, 3, 5, 6, 128, u32::MAX] {
            assert!(Samples::new(n).is_err(), "{n}");
        }
        assert!("four".parse::<Samples>().is_err());
        assert_eq!(" 4".parse::<Samples>().unwrap().count(), 4);
    }

    #[test]
    fn a_scene_files_msaa_accepts_the_counts_and_names_them_otherwise() {
        #[derive(serde::Deserialize)]
        struct File {
            #[allow(dead_code)]
            msaa: Samples,
        }
        assert_eq!(toml::from_str::<File>("msaa = 4").unwrap().msaa.count(), 4);
        for bad in ["msaa = 3", "msaa = -1", "msaa = 99999999999", "msaa = \"four\"", "msaa = 4.0"] {
            let e = toml::from_str::<File>(bad).err().unwrap().to_string();
            assert!(e.contains("1, 2, 4, 8, 16, 32 or 64"), "{bad}: {e}");
        }
    }
}

//! `SHADELAB_DEVICE_MASK`: a testing aid that makes device selection and every feature check behave as if the
//! device lacked what it names, so that the paths other devices take (no geometry shaders, Vulkan 1.2 with
//! extensions, one sample a pixel, no timestamps or pipeline statistics, a driver without lavapipe's measures)
//! run and are tested on the one device a machine has.

use std::fmt;

use ash::vk;

use super::instance::DeviceFeatures;

/// The variable that holds the mask: names separated by commas.
pub const VARIABLE: &str = "SHADELAB_DEVICE_MASK";

/// What a device is made to lack.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct DeviceMask {
    /// `geometry-shader`: flat interpolation takes its path without a geometry stage.
    pub geometry_shader: bool,
    /// `vulkan-1.3`: the instance asks for Vulkan 1.2, so every device is a 1.2 device and dynamic rendering and
    /// synchronization2 come from their extensions.
    pub vulkan_1_3: bool,
    /// `pipeline-statistics`: the statistics queries are not enabled.
    pub pipeline_statistics: bool,
    /// `msaa`: one sample a pixel is all the device offers.
    pub msaa: bool,
    /// `timestamps`: the device cannot time graphics work (`bench` reports wall-clock times).
    pub timestamps: bool,
    /// `driver`: the driver is one shadelab has no measures for, so the lavapipe-specific one (each timestamp
    /// written twice) is not taken.
    pub driver: bool,
}

/// The names the mask takes, in the order of [`DeviceMask::flags`].
const NAMES: [&str; 6] = ["geometry-shader", "vulkan-1.3", "pipeline-statistics", "msaa", "timestamps", "driver"];

/// A mask that names something unknown.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MaskError(String);

impl fmt::Display for MaskError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{VARIABLE} names {:?}, which it does not know; it takes {} (comma-separated)",
            self.0,
            NAMES.join(", ")
        )
    }
}

impl std::error::Error for MaskError {}

impl DeviceMask {
    /// Parses a comma-separated list of names (spaces around them ignored, empty entries skipped).
    pub fn parse(text: &str) -> Result<Self, MaskError> {
        let mut mask = Self::default();
        for name in text.split(',').map(str::trim).filter(|n| !n.is_empty()) {
            let k = NAMES.iter().position(|n| *n == name).ok_or_else(|| MaskError(name.to_string()))?;
            *mask.flags()[k] = true;
        }
        Ok(mask)
    }

    /// The mask of [`VARIABLE`] (none when it is unset).
    pub fn from_env() -> Result<Self, MaskError> {
        std::env::var(VARIABLE).map_or(Ok(Self::default()), |text| Self::parse(&text))
    }

    /// Whether anything is masked.
    pub fn any(&self) -> bool {
        *self != Self::default()
    }

    /// The fields in the order of [`NAMES`].
    fn flags(&mut self) -> [&mut bool; 6] {
        [
            &mut self.geometry_shader,
            &mut self.vulkan_1_3,
            &mut self.pipeline_statistics,
            &mut self.msaa,
            &mut self.timestamps,
            &mut self.driver,
        ]
    }
}

impl DeviceFeatures {
    /// The features as a device lacking what `mask` names offers them: what every check uses.
    pub fn masked(self, mask: &DeviceMask) -> Self {
        Self {
            geometry_shader: self.geometry_shader && !mask.geometry_shader,
            pipeline_statistics: self.pipeline_statistics && !mask.pipeline_statistics,
            sample_counts: if mask.msaa { vk::SampleCountFlags::TYPE_1 } else { self.sample_counts },
            timestamp_bits: if mask.timestamps { 0 } else { self.timestamp_bits },
            driver_id: if mask.driver { vk::DriverId::from_raw(0) } else { self.driver_id },
            ..self
        }
    }
}

impl fmt::Display for DeviceMask {
    /// The names masked, as the variable takes them.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut copy = *self;
        let names: Vec<&str> = copy.flags().iter().zip(NAMES).filter(|(on, _)| ***on).map(|(_, n)| n).collect();
        f.write_str(&names.join(","))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_and_unknown_ones_are_refused_with_the_list() {
        assert_eq!(DeviceMask::parse(""), Ok(DeviceMask::default()));
        let m = DeviceMask::parse(" geometry-shader, msaa ,vulkan-1.3").unwrap();
        assert!(m.geometry_shader && m.msaa && m.vulkan_1_3 && !m.pipeline_statistics && !m.timestamps && m.any());
        assert_eq!(m.to_string(), "geometry-shader,vulkan-1.3,msaa");
        let err = DeviceMask::parse("geometry-shader,tesselation").unwrap_err().to_string();
        assert!(
            err.contains("\"tesselation\"") && err.contains("geometry-shader, vulkan-1.3, pipeline-statistics"),
            "{err}"
        );
    }
}

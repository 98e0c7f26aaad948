//! How an instance's own floats lie in the per-instance GPU buffers that the step kernel reads
//! and writes in its inner loops: the element states and BEM hints (`aero`) and the decimated
//! outputs. Twin of `shaders/shared/layout.wgsl` (keep in sync): the host lays the uploads
//! out, and reads the outputs back, by the same index.
//!
//! - [`Layout::Interleaved`] (the default): index = field × n + instance, n the instances of
//!   the chunk. The invocations of a warp, one per instance, touch consecutive addresses when
//!   they touch the same field, so a warp's load is one or two cache lines instead of 32.
//! - [`Layout::InstanceMajor`]: index = instance × per-instance floats + field, each instance's
//!   floats together; the layout of the CPU twin, and the one a workgroup per instance (whose
//!   invocations take different elements of one instance) reads with the shorter strides.
//!
//! The states (read once at the start of a dispatch and written once at its end) and the wind
//! slices stay instance-major: one element's trilinear interpolation reads six neighbouring
//! floats of its own instance's field, which share a cache line instance-major, while the
//! instances of a warp sit at different azimuths and read different grid cells anyway.

/// The layout of the per-instance buffers; chosen when the stepper is built, for both
/// mappings.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Layout {
    /// Index = field × instances + instance.
    #[default]
    Interleaved,
    /// Index = instance × floats per instance + field.
    InstanceMajor,
}

/// The line of `shaders/shared/layout.wgsl` that [`Layout::source_line`] replaces.
pub const SOURCE_LINE: &str = "const INTERLEAVED: bool = true;";

impl Layout {
    /// Index of float `field` of instance `inst` among `n` instances of `per` floats each.
    pub fn index(self, inst: usize, field: usize, per: usize, n: usize) -> usize {
        match self {
            Layout::Interleaved => field * n + inst,
            Layout::InstanceMajor => inst * per + field,
        }
    }

    /// The WGSL line that selects this layout (in place of [`SOURCE_LINE`]).
    pub fn source_line(self) -> &'static str {
        match self {
            Layout::Interleaved => SOURCE_LINE,
            Layout::InstanceMajor => "const INTERLEAVED: bool = false;",
        }
    }

    /// The layout in words, as `gale bench` prints it.
    pub fn describe(self) -> &'static str {
        match self {
            Layout::Interleaved => "instance-interleaved (field × instances + instance)",
            Layout::InstanceMajor => "instance-major (instance × floats per instance + field)",
        }
    }

    /// `host` (instance-major, `per` floats per instance) laid out for the device.
    pub fn to_device(self, host: &[f32], per: usize) -> Vec<f32> {
        if self == Layout::InstanceMajor || per == 0 {
            return host.to_vec();
        }
        let n = host.len() / per;
        let mut dev = vec![0.0; host.len()];
        for (inst, own) in host.chunks_exact(per).enumerate() {
            for (field, &x) in own.iter().enumerate() {
                dev[self.index(inst, field, per, n)] = x;
            }
        }
        dev
    }

    /// `dev` (laid out for the device, `per` floats per instance) written instance-major into
    /// `host`, of the same length.
    pub fn to_host(self, dev: &[f32], per: usize, host: &mut [f32]) {
        if self == Layout::InstanceMajor || per == 0 {
            host.copy_from_slice(dev);
            return;
        }
        let n = dev.len() / per;
        for (inst, own) in host.chunks_exact_mut(per).enumerate() {
            for (field, x) in own.iter_mut().enumerate() {
                *x = dev[self.index(inst, field, per, n)];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_host_and_device_layouts_round_trip() {
        let host: Vec<f32> = (0..3 * 5).map(|i| i as f32).collect();
        for layout in [Layout::Interleaved, Layout::InstanceMajor] {
            let dev = layout.to_device(&host, 5);
            let mut back = vec![0.0; host.len()];
            layout.to_host(&dev, 5, &mut back);
            assert_eq!(back, host, "{layout:?}");
        }
        // Interleaved: field 1 of the three instances lies at 3..6 (field × n + instance).
        let dev = Layout::Interleaved.to_device(&host, 5);
        assert_eq!(&dev[3..6], &[1.0, 6.0, 11.0]);
    }

    #[test]
    fn the_wgsl_line_is_the_one_the_shader_has() {
        let src = super::super::shaders::LAYOUT;
        assert_eq!(src.matches(SOURCE_LINE).count(), 1);
        assert!(!src.contains(Layout::InstanceMajor.source_line()));
    }
}

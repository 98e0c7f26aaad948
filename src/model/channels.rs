//! The output channels: OpenFAST names, units and sign conventions, in buffer order.

use crate::kernel::types::N_CHANNELS;

/// Family of a channel, which sets its default Wöhler exponent.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    /// Blade loads (composite): m = 10.
    Blade,
    /// Tower, drivetrain and everything else (steel): m = 4.
    Steel,
}

/// One output channel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Channel {
    /// OpenFAST channel name.
    pub name: &'static str,
    /// Units as OpenFAST writes them.
    pub units: &'static str,
    /// What it is and its sign.
    pub description: &'static str,
    /// Material family for the default Wöhler exponent.
    pub family: Family,
}

impl Channel {
    /// Default Wöhler (S-N slope) exponent m (-): 10 for blade channels, 4 otherwise.
    pub fn wohler_exponent(&self) -> f64 {
        match self.family {
            Family::Blade => 10.0,
            Family::Steel => 4.0,
        }
    }
}

/// Every channel, in the order the kernels write them (keep in sync with `write_sample` in
/// `src/kernel/step.rs` and `shaders/step.wgsl`).
pub const CHANNELS: [Channel; N_CHANNELS] = [
    Channel {
        name: "RotSpeed",
        units: "rpm",
        description: "rotor speed, positive turning clockwise seen from upwind",
        family: Family::Steel,
    },
    Channel {
        name: "GenSpeed",
        units: "rpm",
        description: "generator speed on the high-speed shaft",
        family: Family::Steel,
    },
    Channel {
        name: "GenPwr",
        units: "kW",
        description: "electrical generator power (after generator efficiency)",
        family: Family::Steel,
    },
    Channel {
        name: "GenTq",
        units: "kN-m",
        description: "generator torque on the high-speed shaft",
        family: Family::Steel,
    },
    Channel {
        name: "BldPitch1",
        units: "deg",
        description: "blade 1 pitch, positive towards feather",
        family: Family::Blade,
    },
    Channel {
        name: "RotThrust",
        units: "kN",
        description: "aerodynamic rotor thrust along the shaft, positive downwind (no gravity in this model)",
        family: Family::Steel,
    },
    Channel {
        name: "RotTorq",
        units: "kN-m",
        description: "low-speed-shaft torque: aerodynamic torque less rotor inertia times acceleration",
        family: Family::Steel,
    },
    Channel {
        name: "RootMxc1",
        units: "kN-m",
        description: "blade 1 root in-plane bending moment from aerodynamic forces, positive driving the rotor",
        family: Family::Blade,
    },
    Channel {
        name: "RootMyc1",
        units: "kN-m",
        description: "blade 1 root out-of-plane bending moment from aerodynamic forces, positive downwind",
        family: Family::Blade,
    },
    Channel {
        name: "TwrAeroFxt",
        units: "kN",
        description: "aerodynamic drag on the tower, along x (downwind); gale's channel (AeroDyn gives it per node)",
        family: Family::Steel,
    },
    Channel {
        name: "TwrAeroMyt",
        units: "kN-m",
        description: "moment of the tower drag about the tower base, about y (positive for downwind drag); gale's channel",
        family: Family::Steel,
    },
];

/// Index of a channel by name.
pub fn index_of(name: &str) -> Option<usize> {
    CHANNELS.iter().position(|c| c.name == name)
}

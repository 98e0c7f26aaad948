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
        description: "low-speed shaft thrust (ElastoDyn's LSShftFxa), positive downwind: aerodynamic thrust plus the rotor's weight along the tilted shaft less its inertia",
        family: Family::Steel,
    },
    Channel {
        name: "RotTorq",
        units: "kN-m",
        description: "rotor torque, ElastoDyn's: the low-speed shaft's torque, equal to LSShftTq",
        family: Family::Steel,
    },
    Channel {
        name: "RootMxc1",
        units: "kN-m",
        description: "blade 1 root in-plane moment (about the blade's normal n) by force summation: aerodynamic, gravity and inertial loads of the blade in its rigid-body and elastic motion; aerodynamic part positive driving the rotor",
        family: Family::Blade,
    },
    Channel {
        name: "RootMyc1",
        units: "kN-m",
        description: "blade 1 root out-of-plane moment (about −t) by force summation; aerodynamic part positive downwind",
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
    Channel {
        name: "LSShftTq",
        units: "kN-m",
        description: "low-speed-shaft torque: the drivetrain spring and damper (rigid drivetrain: aerodynamic torque less the rotor's spin inertia)",
        family: Family::Steel,
    },
    Channel {
        name: "TwrBsMxt",
        units: "kN-m",
        description: "tower-base roll (side-side) moment about x, by force summation: aerodynamic, gravity and inertial loads",
        family: Family::Steel,
    },
    Channel {
        name: "TwrBsMyt",
        units: "kN-m",
        description: "tower-base pitch (fore-aft) moment about y, positive for downwind thrust, by force summation",
        family: Family::Steel,
    },
    Channel {
        name: "YawBrMxp",
        units: "kN-m",
        description: "roll moment at the yaw bearing (tower top) about x, by force summation on the nacelle and rotor",
        family: Family::Steel,
    },
    Channel {
        name: "YawBrMyp",
        units: "kN-m",
        description: "pitch moment at the yaw bearing about y, by force summation on the nacelle and rotor",
        family: Family::Steel,
    },
    Channel {
        name: "TTDspFA",
        units: "m",
        description: "tower-top fore-aft displacement, positive downwind",
        family: Family::Steel,
    },
    Channel {
        name: "TTDspSS",
        units: "m",
        description: "tower-top side-side displacement, positive along y",
        family: Family::Steel,
    },
    Channel {
        name: "RootMxc2",
        units: "kN-m",
        description: "blade 2 root in-plane moment, as RootMxc1",
        family: Family::Blade,
    },
    Channel {
        name: "RootMxc3",
        units: "kN-m",
        description: "blade 3 root in-plane moment, as RootMxc1",
        family: Family::Blade,
    },
    Channel {
        name: "RootMyc2",
        units: "kN-m",
        description: "blade 2 root out-of-plane moment, as RootMyc1",
        family: Family::Blade,
    },
    Channel {
        name: "RootMyc3",
        units: "kN-m",
        description: "blade 3 root out-of-plane moment, as RootMyc1",
        family: Family::Blade,
    },
    Channel {
        name: "RootMxb1",
        units: "kN-m",
        description: "blade 1 root edgewise moment in ElastoDyn's b frame (turned with the pitch): RootMxc1 cos(pitch) - RootMyc1 sin(pitch)",
        family: Family::Blade,
    },
    Channel {
        name: "RootMyb1",
        units: "kN-m",
        description: "blade 1 root flapwise moment in ElastoDyn's b frame: RootMxc1 sin(pitch) + RootMyc1 cos(pitch), so that RootMyc1 = -RootMxb1 sin(pitch) + RootMyb1 cos(pitch) as in OpenFAST",
        family: Family::Blade,
    },
    Channel {
        name: "OoPDefl1",
        units: "m",
        description: "blade 1 out-of-plane tip deflection from the undeflected coned blade, along the element normal (downwind)",
        family: Family::Blade,
    },
    Channel {
        name: "IPDefl1",
        units: "m",
        description: "blade 1 in-plane tip deflection, towards the trailing edge (against the rotation)",
        family: Family::Blade,
    },
    Channel {
        name: "RtAeroFxh",
        units: "N",
        description: "aerodynamic rotor thrust along the shaft, positive downwind (AeroDyn's RtAeroFxh)",
        family: Family::Steel,
    },
    Channel {
        name: "RtAeroMxh",
        units: "N-m",
        description: "aerodynamic rotor torque about the shaft, positive with the rotation (AeroDyn's RtAeroMxh)",
        family: Family::Steel,
    },
    Channel {
        name: "RtAeroCp",
        units: "-",
        description: "rotor power coefficient, aerodynamic torque times rotor speed over ½ρAV³, with AeroDyn's disk-averaged inflow V along the shaft (RtVAvgxh) and its area A = π r_max², r_max the tip nodes' largest distance from the shaft axis (RtArea); 0 where |V| < 0.04 m/s",
        family: Family::Steel,
    },
    Channel {
        name: "RtAeroCt",
        units: "-",
        description: "rotor thrust coefficient, RtAeroFxh over ½ρAV², V and A as for RtAeroCp",
        family: Family::Steel,
    },
    Channel {
        name: "RtTSR",
        units: "-",
        description: "tip-speed ratio, rotor speed times r_max over V (as for RtAeroCp)",
        family: Family::Steel,
    },
    Channel {
        name: "Wind1VelX",
        units: "m/s",
        description: "undisturbed wind along ground x (downwind) at hub height on the yaw axis, InflowWind's first output point of the OpenFAST decks",
        family: Family::Steel,
    },
    Channel {
        name: "Azimuth",
        units: "deg",
        description: "blade 1 azimuth, 0 pointing up, increasing with the rotation, 0..360",
        family: Family::Steel,
    },
    Channel {
        name: "TipDxc1",
        units: "m",
        description: "blade 1 out-of-plane tip deflection: ElastoDyn's other name for OoPDefl1",
        family: Family::Blade,
    },
    Channel {
        name: "TipDyc1",
        units: "m",
        description: "blade 1 in-plane tip deflection: ElastoDyn's other name for IPDefl1",
        family: Family::Blade,
    },
];

/// Index of a channel by name.
pub fn index_of(name: &str) -> Option<usize> {
    CHANNELS.iter().position(|c| c.name == name)
}

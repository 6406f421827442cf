//! Output channels: OpenFAST names and units, so users' tools read fowt's files as they read
//! OpenFAST's. Defined once for every backend.

/// One output channel.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Channel {
    /// OpenFAST channel name.
    pub name: String,
    /// Unit as OpenFAST writes it.
    pub unit: &'static str,
    /// A fatigue channel by default: its turning points feed rainflow counting.
    pub fatigue: bool,
}

/// The platform DOF channels, in OpenFAST order: surge, sway, heave (m), roll, pitch, yaw
/// (deg).
pub const PLATFORM_DOFS: [&str; 6] = [
    "PtfmSurge",
    "PtfmSway",
    "PtfmHeave",
    "PtfmRoll",
    "PtfmPitch",
    "PtfmYaw",
];

/// Fatigue channels by default (names or prefixes): blade-root flapwise and tower-base
/// fore-aft bending, and every fairlead and anchor tension.
const FATIGUE: [&str; 4] = ["RootMyb1", "TwrBsMyt", "FAIRTEN", "ANCHTEN"];

/// The fixed channels of `fowt run` as one list: the variant is the OpenFAST name, its
/// position the column. `Fixed::X.index()` is X's column on every backend (the CPU's
/// outputs, the GPU kernel's output slots `CH_X` of src/gpu/constants.rs, the tests'
/// expected columns); the tensions of the mooring lines follow them.
macro_rules! fixed_channels {
    ($($name:ident: $unit:literal),* $(,)?) => {
        /// A fixed output channel of `fowt run`, in output order.
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum Fixed {
            $(
                #[doc = concat!("`", stringify!($name), "`, ", $unit, ".")]
                $name
            ),*
        }

        impl Fixed {
            /// Every fixed channel, in output order.
            pub const ALL: &'static [Fixed] = &[$(Fixed::$name),*];

            /// OpenFAST channel name.
            pub fn name(self) -> &'static str {
                match self {
                    $(Fixed::$name => stringify!($name)),*
                }
            }

            /// Unit as OpenFAST writes it.
            pub fn unit(self) -> &'static str {
                match self {
                    $(Fixed::$name => $unit),*
                }
            }
        }
    };
}

fixed_channels! {
    Time: "s",
    Wave1Elev: "m",
    PtfmSurge: "m",
    PtfmSway: "m",
    PtfmHeave: "m",
    PtfmRoll: "deg",
    PtfmPitch: "deg",
    PtfmYaw: "deg",
    RotSpeed: "rpm",
    GenSpeed: "rpm",
    BldPitch1: "deg",
    GenTq: "kN-m",
    GenPwr: "kW",
    RotThrust: "kN",
    RtAeroFxh: "kN",
    RotTorq: "kN-m",
    RtVAvgxh: "m/s",
    LSShftTq: "kN-m",
    RootMxb1: "kN-m",
    RootMyb1: "kN-m",
    TwrBsFxt: "kN",
    TwrBsFyt: "kN",
    TwrBsMxt: "kN-m",
    TwrBsMyt: "kN-m",
    YawBrFxp: "kN",
    YawBrFyp: "kN",
    YawBrFzp: "kN",
    YawBrMxp: "kN-m",
    YawBrMyp: "kN-m",
    YawBrMzp: "kN-m",
    PtfmTVxt: "m/s",
    PtfmTVyt: "m/s",
    PtfmTVzt: "m/s",
    PtfmTAxt: "m/s^2",
    PtfmTAyt: "m/s^2",
    PtfmTAzt: "m/s^2",
    Wind1VelX: "m/s",
    Wind1VelY: "m/s",
    Wind1VelZ: "m/s",
}

impl Fixed {
    /// Column of this channel in the outputs.
    pub const fn index(self) -> usize {
        self as usize
    }
}

/// Number of fixed channels; the line tensions start at this column.
pub const FIXED_CHANNELS: usize = Fixed::ALL.len();

/// The flexible tower's channels (ElastoDyn names and units), written after the line
/// tensions when the scenario has tower DOFs: the tower-top fore-aft and side-to-side
/// deflections (in the tower-base frame) and the four modal coordinates.
pub const TOWER_CHANNELS: [&str; 6] =
    ["TTDspFA", "TTDspSS", "Q_TFA1", "Q_TFA2", "Q_TSS1", "Q_TSS2"];

/// The channels written by `fowt run`, in order, for a system with `lines` mooring lines
/// (the [`Fixed`] channels, FAIRTEN1 … FAIRTENn, ANCHTEN1 … ANCHTENn); a scenario with a
/// flexible tower adds [`TOWER_CHANNELS`] ([`crate::scenario::Scenario::channels`]).
pub fn channels(lines: usize) -> Vec<Channel> {
    let channel = |name: String, unit| {
        let fatigue = FATIGUE.iter().any(|f| name.starts_with(f));
        Channel {
            name,
            unit,
            fatigue,
        }
    };
    let mut out: Vec<Channel> = Fixed::ALL
        .iter()
        .map(|f| channel(f.name().to_string(), f.unit()))
        .collect();
    out.extend((1..=lines).map(|i| channel(format!("FAIRTEN{i}"), "kN")));
    out.extend((1..=lines).map(|i| channel(format!("ANCHTEN{i}"), "kN")));
    out
}

/// The flexible blades' channels (ElastoDyn names and units), written after the tower's when
/// the scenario has blade DOFs: blade 1's tip deflection out of and in the coned rotor plane
/// (OoPDefl1 and IPDefl1, the same as TipDxc1 and TipDyc1 in ElastoDyn) and its three modal
/// coordinates.
pub const BLADE_CHANNELS: [&str; 7] = [
    "OoPDefl1", "IPDefl1", "TipDxc1", "TipDyc1", "Q_BF1", "Q_BF2", "Q_BE1",
];

/// [`channels`] followed by [`TOWER_CHANNELS`] when `flexible_tower`.
pub fn with_tower(lines: usize, flexible_tower: bool) -> Vec<Channel> {
    with_flexible(lines, flexible_tower, false)
}

/// [`channels`] followed by [`TOWER_CHANNELS`] when `flexible_tower` and [`BLADE_CHANNELS`]
/// when `flexible_blades`.
pub fn with_flexible(lines: usize, flexible_tower: bool, flexible_blades: bool) -> Vec<Channel> {
    let mut out = channels(lines);
    let metres = |names: &[&str]| -> Vec<Channel> {
        names
            .iter()
            .map(|n| Channel {
                name: n.to_string(),
                unit: "m",
                fatigue: false,
            })
            .collect()
    };
    if flexible_tower {
        out.extend(metres(&TOWER_CHANNELS));
    }
    if flexible_blades {
        out.extend(metres(&BLADE_CHANNELS));
    }
    out
}

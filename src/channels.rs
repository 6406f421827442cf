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

/// The channels written by `fowt run`, in order, for a system with `lines` mooring lines
/// (FAIRTEN1 … FAIRTENn, ANCHTEN1 … ANCHTENn).
pub fn channels(lines: usize) -> Vec<Channel> {
    let fixed = [
        ("Time", "s"),
        ("Wave1Elev", "m"),
        ("PtfmSurge", "m"),
        ("PtfmSway", "m"),
        ("PtfmHeave", "m"),
        ("PtfmRoll", "deg"),
        ("PtfmPitch", "deg"),
        ("PtfmYaw", "deg"),
        ("RotSpeed", "rpm"),
        ("GenSpeed", "rpm"),
        ("BldPitch1", "deg"),
        ("GenTq", "kN-m"),
        ("GenPwr", "kW"),
        ("RotThrust", "kN"),
        ("RtAeroFxh", "kN"),
        ("RotTorq", "kN-m"),
        ("RtVAvgxh", "m/s"),
        ("LSShftTq", "kN-m"),
        ("RootMxb1", "kN-m"),
        ("RootMyb1", "kN-m"),
        ("TwrBsFxt", "kN"),
        ("TwrBsFyt", "kN"),
        ("TwrBsMxt", "kN-m"),
        ("TwrBsMyt", "kN-m"),
        ("PtfmTVxt", "m/s"),
        ("PtfmTVyt", "m/s"),
        ("PtfmTVzt", "m/s"),
        ("PtfmTAxt", "m/s^2"),
        ("PtfmTAyt", "m/s^2"),
        ("PtfmTAzt", "m/s^2"),
    ];
    let channel = |name: String, unit| {
        let fatigue = FATIGUE.iter().any(|f| name.starts_with(f));
        Channel {
            name,
            unit,
            fatigue,
        }
    };
    let mut out: Vec<Channel> = fixed
        .iter()
        .map(|(n, u)| channel(n.to_string(), u))
        .collect();
    out.extend((1..=lines).map(|i| channel(format!("FAIRTEN{i}"), "kN")));
    out.extend((1..=lines).map(|i| channel(format!("ANCHTEN{i}"), "kN")));
    out
}

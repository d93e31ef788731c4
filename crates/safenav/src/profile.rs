//! The two readings of the paper: `paper` (as literal as it can be read) and `safenav` (ours).

use serde::{Deserialize, Serialize};

/// Which reading of the paper an algorithm follows. Every difference between the two is also a
/// named option of the algorithm's parameters, so each can be ablated on its own.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Profile {
    /// The paper as literally as it can be read.
    Paper,
    /// safenav's improved version (the default).
    #[default]
    Safenav,
}

impl Profile {
    /// Both profiles, paper first.
    pub const ALL: [Profile; 2] = [Profile::Paper, Profile::Safenav];

    /// The lowercase name used on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Profile::Paper => "paper",
            Profile::Safenav => "safenav",
        }
    }
}

impl std::fmt::Display for Profile {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Profile {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "paper" => Ok(Profile::Paper),
            "safenav" => Ok(Profile::Safenav),
            other => Err(format!(
                "unknown profile {other:?} (expected \"paper\" or \"safenav\")"
            )),
        }
    }
}

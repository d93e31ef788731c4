//! The node's state machine: what the node is doing, derived from what it has received.
//!
//! The phase is a pure function of a few facts (is there a usable map, a goal and what became of
//! it, how fresh and how sane the odometry is), updated by events. Deriving the phase rather than
//! storing it means no event order can leave the node "driving" on a stale or refused input: any
//! missing fact wins over driving. Precedence, first match:
//!
//! | fact                                   | phase                                   |
//! |----------------------------------------|-----------------------------------------|
//! | no usable map (none, or refused)       | `no-map` / `stopped: invalid-input`     |
//! | no goal                                | `waiting-for-goal`                      |
//! | goal refused / no path                 | `stopped: invalid-input` / `no-path`    |
//! | goal reached                           | `arrived`                               |
//! | no odometry yet, refused odometry      | `stopped: no-odom` / `invalid-input`    |
//! | newest odometry older than watchdog    | `stopped: odom-watchdog`                |
//! | goal received, not planned yet         | `waiting-for-goal`                      |
//! | the navigator failed this cycle        | `stopped: navigator`                    |
//! | otherwise                              | `driving`                               |

/// Why the robot is held still.
#[derive(Debug, Clone, PartialEq)]
pub enum StopReason {
    /// No odometry has arrived since the goal.
    NoOdom,
    /// The newest odometry is older than the watchdog period.
    OdomWatchdog {
        /// Its age (s).
        age_s: f64,
    },
    /// An input was refused (the message says which field).
    InvalidInput(String),
    /// The global planner found no path to the goal.
    NoPath(String),
    /// The navigator reported an error this cycle.
    Navigator(String),
}

impl StopReason {
    /// A short machine-readable name (`odom-watchdog`).
    pub fn code(&self) -> &'static str {
        match self {
            StopReason::NoOdom => "no-odom",
            StopReason::OdomWatchdog { .. } => "odom-watchdog",
            StopReason::InvalidInput(_) => "invalid-input",
            StopReason::NoPath(_) => "no-path",
            StopReason::Navigator(_) => "navigator",
        }
    }

    /// A sentence for a person.
    pub fn detail(&self) -> String {
        match self {
            StopReason::NoOdom => "no odometry received yet".into(),
            StopReason::OdomWatchdog { age_s } => {
                format!("newest odometry is {age_s:.2} s old: stopped until it resumes")
            }
            StopReason::InvalidInput(s) | StopReason::NoPath(s) | StopReason::Navigator(s) => {
                s.clone()
            }
        }
    }
}

/// What the node is doing.
#[derive(Debug, Clone, PartialEq)]
pub enum Phase {
    /// No map received yet.
    NoMap,
    /// A map, no goal.
    WaitingForGoal,
    /// Following the plan.
    Driving,
    /// At the goal: stopped, waiting for the next one.
    Arrived,
    /// Held still, and why.
    Stopped(StopReason),
}

impl Phase {
    /// The status topic's spelling.
    pub fn name(&self) -> &'static str {
        match self {
            Phase::NoMap => "no-map",
            Phase::WaitingForGoal => "waiting-for-goal",
            Phase::Driving => "driving",
            Phase::Arrived => "arrived",
            Phase::Stopped(_) => "stopped",
        }
    }

    /// Only while driving may the node command a non-zero velocity.
    pub fn may_drive(&self) -> bool {
        matches!(self, Phase::Driving)
    }
}

/// What became of the latest goal.
#[derive(Debug, Clone, PartialEq)]
pub enum GoalState {
    /// None received (or none since the map).
    None,
    /// Received, not planned yet (no map or no odometry yet): planned as soon as both are here.
    Pending,
    /// Being driven to.
    Active,
    /// Reached.
    Reached,
    /// Refused, with the reason.
    Refused(StopReason),
}

/// The facts the phase is derived from.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeState {
    map_ok: bool,
    map_error: Option<String>,
    goal: GoalState,
    /// Time (s, node clock) of the newest good odometry.
    last_odom_s: Option<f64>,
    odom_error: Option<String>,
    nav_error: Option<String>,
    watchdog_s: f64,
}

impl NodeState {
    /// Nothing received; odometry older than `watchdog_s` stops the robot.
    pub fn new(watchdog_s: f64) -> Self {
        Self {
            map_ok: false,
            map_error: None,
            goal: GoalState::None,
            last_odom_s: None,
            odom_error: None,
            nav_error: None,
            watchdog_s,
        }
    }

    /// A usable map arrived (the node has (re)built its navigator if a goal is active).
    pub fn map_accepted(&mut self) {
        self.map_ok = true;
        self.map_error = None;
    }

    /// A map was refused. With a usable map already, the node keeps it (the error is still
    /// reported); without one, it stays stopped.
    pub fn map_refused(&mut self, reason: String) {
        self.map_error = Some(reason);
    }

    /// A goal arrived that cannot be planned yet (no map or no odometry).
    pub fn goal_pending(&mut self) {
        self.goal = GoalState::Pending;
    }

    /// A goal was accepted and planned.
    pub fn goal_accepted(&mut self) {
        self.goal = GoalState::Active;
        self.nav_error = None;
    }

    /// A goal was refused (bad input or no path).
    pub fn goal_refused(&mut self, reason: StopReason) {
        self.goal = GoalState::Refused(reason);
    }

    /// The goal was reached.
    pub fn goal_reached(&mut self) {
        if self.goal == GoalState::Active {
            self.goal = GoalState::Reached;
        }
    }

    /// The current goal's state.
    pub fn goal(&self) -> &GoalState {
        &self.goal
    }

    /// True when a usable map is held.
    pub fn has_map(&self) -> bool {
        self.map_ok
    }

    /// The last refused map's reason, if the latest map was refused.
    pub fn map_error(&self) -> Option<&str> {
        self.map_error.as_deref()
    }

    /// Good odometry at `now_s`.
    pub fn odom_ok(&mut self, now_s: f64) {
        self.last_odom_s = Some(now_s);
        self.odom_error = None;
    }

    /// Refused odometry: the robot stops until a good one arrives.
    pub fn odom_refused(&mut self, reason: String) {
        self.odom_error = Some(reason);
    }

    /// The navigator's result of the last cycle (`None` = fine).
    pub fn set_nav_error(&mut self, error: Option<String>) {
        self.nav_error = error;
    }

    /// The phase at `now_s`.
    pub fn phase(&self, now_s: f64) -> Phase {
        if !self.map_ok {
            return match &self.map_error {
                Some(e) => Phase::Stopped(StopReason::InvalidInput(e.clone())),
                None => Phase::NoMap,
            };
        }
        match &self.goal {
            GoalState::None => return Phase::WaitingForGoal,
            GoalState::Refused(r) => return Phase::Stopped(r.clone()),
            GoalState::Reached => return Phase::Arrived,
            GoalState::Active | GoalState::Pending => {}
        }
        if let Some(e) = &self.odom_error {
            return Phase::Stopped(StopReason::InvalidInput(e.clone()));
        }
        let Some(t) = self.last_odom_s else {
            return Phase::Stopped(StopReason::NoOdom);
        };
        let age_s = now_s - t;
        if age_s > self.watchdog_s {
            return Phase::Stopped(StopReason::OdomWatchdog { age_s });
        }
        if self.goal == GoalState::Pending {
            // Planned at the next odometry.
            return Phase::WaitingForGoal;
        }
        if let Some(e) = &self.nav_error {
            return Phase::Stopped(StopReason::Navigator(e.clone()));
        }
        Phase::Driving
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn driving() -> NodeState {
        let mut s = NodeState::new(0.5);
        s.map_accepted();
        s.goal_accepted();
        s.odom_ok(10.0);
        s
    }

    #[test]
    fn the_happy_path_no_map_waiting_driving_arrived() {
        let mut s = NodeState::new(0.5);
        assert_eq!(s.phase(0.0), Phase::NoMap);
        s.goal_pending();
        assert_eq!(
            s.phase(0.0),
            Phase::NoMap,
            "a goal without a map does not drive"
        );
        s.map_accepted();
        assert_eq!(s.phase(0.0), Phase::Stopped(StopReason::NoOdom));
        s.odom_ok(1.0);
        assert_eq!(
            s.phase(1.0),
            Phase::WaitingForGoal,
            "pending: planned at this odometry"
        );
        s.goal_accepted();
        assert!(s.phase(1.1).may_drive());
        s.goal_reached();
        assert_eq!(s.phase(1.2), Phase::Arrived);
        s.goal_accepted();
        assert_eq!(s.phase(1.2), Phase::Driving, "a new goal drives again");
    }

    #[test]
    fn the_watchdog_stops_and_fresh_odometry_resumes() {
        let mut s = driving();
        assert_eq!(s.phase(10.5), Phase::Driving);
        match s.phase(10.7) {
            Phase::Stopped(r @ StopReason::OdomWatchdog { .. }) => {
                assert_eq!(r.code(), "odom-watchdog");
                assert!(r.detail().contains("0.70 s old"), "{}", r.detail());
            }
            p => panic!("{p:?}"),
        }
        s.odom_ok(10.8);
        assert_eq!(s.phase(10.8), Phase::Driving);
    }

    #[test]
    fn refused_inputs_stop_with_their_reason() {
        let mut s = driving();
        s.odom_refused("odom: field `pose.pose.position.x` is not finite (NaN)".into());
        let p = s.phase(10.0);
        assert!(!p.may_drive());
        assert!(
            matches!(&p, Phase::Stopped(StopReason::InvalidInput(m)) if m.contains("position.x"))
        );
        s.odom_ok(10.1);
        assert!(s.phase(10.1).may_drive());

        s.goal_refused(StopReason::NoPath("no global path".into()));
        assert_eq!(s.phase(10.1).name(), "stopped");
        s.set_nav_error(Some("x".into()));
        s.goal_accepted();
        assert!(
            s.phase(10.1).may_drive(),
            "a new goal clears the navigator error"
        );
    }

    #[test]
    fn a_refused_first_map_stops_but_a_refused_update_keeps_the_old_map() {
        let mut s = NodeState::new(0.5);
        s.map_refused("map: data has 5 cells".into());
        assert!(matches!(
            s.phase(0.0),
            Phase::Stopped(StopReason::InvalidInput(_))
        ));
        let mut s = driving();
        s.map_refused("map: data has 5 cells".into());
        assert_eq!(s.phase(10.0), Phase::Driving);
        assert!(s.map_error().is_some());
    }
}

//! The integration tests' way to ask the DWA for one cycle (the trait's request, built from the
//! positional arguments the tests vary).

use safenav::{
    Dwa, LocalCommand, LocalError, LocalPlanner, LocalRequest, ObstacleView, Point2, RobotState,
    Weights,
};

/// One DWA cycle through [`LocalPlanner`] at the configured control period.
pub fn ask(
    dwa: &mut Dwa,
    state: &RobotState,
    local_goal: Point2,
    view: &ObstacleView<'_>,
    weights: Weights,
    global_cost: Option<&dyn Fn(Point2) -> f64>,
    braking_room_m: Option<f64>,
) -> Result<LocalCommand, LocalError> {
    let dt_s = dwa.params().control_period_s;
    dwa.command(&LocalRequest {
        state: *state,
        local_goal,
        view: *view,
        weights: Some(weights),
        global_cost,
        braking_room_m,
        dt_s,
        clearance_margin_m: None,
    })
}

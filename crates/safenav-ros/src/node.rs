//! The ROS 1 side: subscribes, publishes, runs [`NodeCore`] on a single-threaded tokio loop,
//! and on SIGINT/SIGTERM publishes a zero velocity and drops every handle before returning
//! (so the master unregisters the node: a node killed with live handles stays listed).

use std::time::{Duration, Instant};

use roslibrust::ros1::{NodeHandle, Publisher};
use tokio::signal::unix::{SignalKind, signal};

use crate::config::NodeConfig;
use crate::core::{NodeCore, Outputs};
use crate::msgs::{geometry_msgs, nav_msgs, sensor_msgs, std_msgs, tf2_msgs};
use crate::out_msg::{path_of_points, path_of_poses, twist};

/// Prints one log line on stderr with the node's elapsed time.
pub fn log(start: Instant, line: &str) {
    eprintln!("[safenav-ros {:8.3}] {line}", start.elapsed().as_secs_f64());
}

struct Pubs {
    cmd_vel: Publisher<geometry_msgs::Twist>,
    plan: Publisher<nav_msgs::Path>,
    grid_plan: Publisher<nav_msgs::Path>,
    local_plan: Publisher<nav_msgs::Path>,
    status: Publisher<std_msgs::String>,
}

impl Pubs {
    async fn send(&self, core: &mut NodeCore, cfg: &NodeConfig, out: Outputs, start: Instant) {
        let frame = cfg.map_frame.as_str();
        let mut failures = Vec::new();
        if let Some((v, w)) = out.cmd
            && let Err(e) = self.cmd_vel.publish(&twist(v, w)).await
        {
            failures.push(format!("cmd_vel: {e}"));
        }
        if let Some(p) = &out.plan
            && let Err(e) = self.plan.publish(&path_of_points(frame, p)).await
        {
            failures.push(format!("plan: {e}"));
        }
        if let Some(p) = &out.grid_plan
            && let Err(e) = self.grid_plan.publish(&path_of_points(frame, p)).await
        {
            failures.push(format!("plan_grid: {e}"));
        }
        if let Some(p) = &out.local_plan
            && let Err(e) = self.local_plan.publish(&path_of_poses(frame, p)).await
        {
            failures.push(format!("local_plan: {e}"));
        }
        if out.status {
            let data = core.status_line(start.elapsed().as_secs_f64());
            if let Err(e) = self.status.publish(&std_msgs::String { data }).await {
                failures.push(format!("status: {e}"));
            }
        }
        for line in core.take_log() {
            log(start, &line);
        }
        for f in failures {
            log(start, &format!("publish failed: {f}"));
        }
    }
}

/// Runs the node until SIGINT or SIGTERM. Errors: the master is unreachable, a topic cannot be
/// advertised or subscribed.
pub async fn run(cfg: NodeConfig, master_uri: &str) -> Result<(), String> {
    let start = Instant::now();
    let t = cfg.topics.clone();
    let ros = |what: &str, e: &dyn std::fmt::Display| format!("{what}: {e}");
    let nh = NodeHandle::new(master_uri, &cfg.node_name)
        .await
        .map_err(|e| ros(&format!("connecting to the ROS master at {master_uri}"), &e))?;
    log(
        start,
        &format!(
            "registered as /{} with {master_uri}",
            cfg.node_name.trim_start_matches('/')
        ),
    );
    let pubs = Pubs {
        cmd_vel: nh
            .advertise(&t.cmd_vel, 10, false)
            .await
            .map_err(|e| ros(&t.cmd_vel, &e))?,
        // Plans are latched: a late `rostopic echo /plan -n 1` still gets the current one.
        plan: nh
            .advertise(&t.plan, 1, true)
            .await
            .map_err(|e| ros(&t.plan, &e))?,
        grid_plan: nh
            .advertise(&t.grid_plan, 1, true)
            .await
            .map_err(|e| ros(&t.grid_plan, &e))?,
        local_plan: nh
            .advertise(&t.local_plan, 5, false)
            .await
            .map_err(|e| ros(&t.local_plan, &e))?,
        status: nh
            .advertise(&t.status, 5, true)
            .await
            .map_err(|e| ros(&t.status, &e))?,
    };
    let mut map_sub = nh
        .subscribe::<nav_msgs::OccupancyGrid>(&t.map, 1)
        .await
        .map_err(|e| ros(&t.map, &e))?;
    let mut odom_sub = nh
        .subscribe::<nav_msgs::Odometry>(&t.odom, 10)
        .await
        .map_err(|e| ros(&t.odom, &e))?;
    let mut scan_sub = nh
        .subscribe::<sensor_msgs::LaserScan>(&t.scan, 5)
        .await
        .map_err(|e| ros(&t.scan, &e))?;
    let mut goal_sub = nh
        .subscribe::<geometry_msgs::PoseStamped>(&t.goal, 5)
        .await
        .map_err(|e| ros(&t.goal, &e))?;
    let mut tf_sub = nh
        .subscribe::<tf2_msgs::TFMessage>(&t.tf, 50)
        .await
        .map_err(|e| ros(&t.tf, &e))?;
    let mut sigterm = signal(SignalKind::terminate()).map_err(|e| ros("SIGTERM handler", &e))?;
    let mut sigint = signal(SignalKind::interrupt()).map_err(|e| ros("SIGINT handler", &e))?;

    let mut core = NodeCore::new(cfg.clone());
    let period = Duration::from_secs_f64(cfg.control_period_s);
    let mut tick = tokio::time::interval(period);
    tick.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
    let now = || start.elapsed().as_secs_f64();
    let bad = |topic: &str, e: &dyn std::fmt::Display| format!("{topic}: message refused: {e}");
    let out = core.on_tick(now());
    pubs.send(&mut core, &cfg, out, start).await;
    loop {
        tokio::select! {
            m = map_sub.next() => match m {
                Some(Ok(m)) => {
                    let out = core.on_map(now(), &m);
                    pubs.send(&mut core, &cfg, out, start).await;
                }
                Some(Err(e)) => log(start, &bad(&t.map, &e)),
                None => { log(start, "map subscription closed"); break; }
            },
            m = odom_sub.next() => match m {
                Some(Ok(m)) => {
                    let received = Instant::now();
                    let out = core.on_odom(now(), &m);
                    let cycled = out.local_plan.is_some();
                    pubs.send(&mut core, &cfg, out, start).await;
                    if cycled {
                        core.record_latency_ms(received.elapsed().as_secs_f64() * 1e3);
                    }
                    // After the command is out (and the latency taken): the cycle's replan.
                    let out = core.between_cycles();
                    pubs.send(&mut core, &cfg, out, start).await;
                }
                Some(Err(e)) => log(start, &bad(&t.odom, &e)),
                None => { log(start, "odom subscription closed"); break; }
            },
            m = scan_sub.next() => match m {
                Some(Ok(m)) => core.on_scan(now(), &m),
                Some(Err(e)) => log(start, &bad(&t.scan, &e)),
                None => { log(start, "scan subscription closed"); break; }
            },
            m = goal_sub.next() => match m {
                Some(Ok(m)) => {
                    let out = core.on_goal(now(), &m);
                    pubs.send(&mut core, &cfg, out, start).await;
                }
                Some(Err(e)) => log(start, &bad(&t.goal, &e)),
                None => { log(start, "goal subscription closed"); break; }
            },
            m = tf_sub.next() => match m {
                Some(Ok(m)) => core.on_tf(&m),
                Some(Err(e)) => log(start, &bad(&t.tf, &e)),
                None => { log(start, "tf subscription closed"); break; }
            },
            _ = tick.tick() => {
                let out = core.on_tick(now());
                pubs.send(&mut core, &cfg, out, start).await;
                let out = core.between_cycles();
                pubs.send(&mut core, &cfg, out, start).await;
            }
            _ = sigterm.recv() => { log(start, "SIGTERM: stopping the robot"); break; }
            _ = sigint.recv() => { log(start, "SIGINT: stopping the robot"); break; }
        }
    }
    // Zero velocity, then drop every handle so the master unregisters us.
    if let Err(e) = pubs.cmd_vel.publish(&twist(0.0, 0.0)).await {
        log(start, &format!("final zero velocity not published: {e}"));
    }
    // Give the zero command time to leave the socket before the publication is torn down.
    tokio::time::sleep(Duration::from_millis(100)).await;
    drop((map_sub, odom_sub, scan_sub, goal_sub, tf_sub));
    drop(pubs);
    drop(nh);
    tokio::time::sleep(Duration::from_millis(300)).await;
    log(start, "shut down");
    Ok(())
}

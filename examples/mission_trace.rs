//! One mission on a built-in scenario (B by default), printing every state
//! transition of the mission loop (SPEC §6) and what each one did.
//!
//! Run with `cargo run --release --example mission_trace [SCENARIO] [PLANNER] [SEED]`.

use indoorsim_sim::{MissionEvent, MissionObserver, MissionState, PlannerChoice, PreparedScenario, run_seed};

/// Prints transitions and the events between them.
struct Printer {
    step: u64,
}

impl MissionObserver for Printer {
    fn on_event(&mut self, event: &MissionEvent<'_>) {
        match event {
            MissionEvent::Sensed { time_s, local_map, .. } => {
                println!("        t={time_s:7.2}s  sensed: {} cells known", local_map.hit_count())
            }
            MissionEvent::Planned { time_s, plan } => println!(
                "        t={time_s:7.2}s  planned {} points, {:.1} cells, tree {}",
                plan.route.len(),
                plan.length(),
                plan.stats.tree_size
            ),
            MissionEvent::PlanFailed { error, .. } => println!("        planner failed: {error}"),
            MissionEvent::Moved { segment } => {
                let end = segment.end_pose();
                println!("        moved to ({:.1}, {:.1}) heading {:.2} rad", end.x, end.y, end.theta)
            }
            MissionEvent::ControlPointReached { index } => println!("        reached control point {index}"),
            MissionEvent::Finished { outcome } => println!("        finished: {outcome:?}"),
            _ => {}
        }
    }

    fn on_transition(&mut self, from: &MissionState, to: &MissionState) {
        self.step += 1;
        println!("{:5}  {} -> {}", self.step, name(from), name(to));
    }
}

/// The state's name without its payload.
fn name(state: &MissionState) -> &'static str {
    match state {
        MissionState::Sense => "Sense",
        MissionState::Evaluate => "Evaluate",
        MissionState::Plan => "Plan",
        MissionState::Turn { .. } => "Turn",
        MissionState::Travel { .. } => "Travel",
        MissionState::Done(_) => "Done",
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let scenario = args.next().unwrap_or_else(|| "B".into());
    let planner = args.next().unwrap_or_else(|| "rrt-connect".into());
    let seed = args.next().map(|s| s.parse()).transpose()?.unwrap_or_else(|| run_seed(0, 0));
    let prepared = PreparedScenario::load(&scenario)?;
    let record = prepared.run(&PlannerChoice::named(planner), 0, seed, &mut Printer { step: 0 })?;
    println!("{}", serde_json::to_string_pretty(&record)?);
    Ok(())
}

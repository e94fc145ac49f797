//! Time histories of a run, one column per quantity (structure of arrays: the measures scan
//! single columns).

use serde::Serialize;

/// Every physics step of a run. Positions are measured from the start position (the unloaded
/// geometry in a crash, the seated equilibrium under gravity), downward positive, SI.
#[derive(Debug, Clone, Default, Serialize)]
pub struct History {
    pub time: Vec<f64>,
    pub floor_position: Vec<f64>,
    pub floor_velocity: Vec<f64>,
    pub floor_acceleration: Vec<f64>,
    /// z1..z5.
    pub position: [Vec<f64>; 5],
    /// ż1..ż5.
    pub velocity: [Vec<f64>; 5],
    /// z̈1..z̈5 (the deceleration is the negative).
    pub acceleration: [Vec<f64>; 5],
    /// z1 - z0 (absolute: the end-stop acts beyond ±z_st of it).
    pub stroke: Vec<f64>,
    /// F0 held over the step (u_pf for the semi-active seat), N.
    pub yield_force_command: Vec<f64>,
    /// Desired (clipped, unfiltered) force u_p, N; equals F0 for the passive seats.
    pub desired_force: Vec<f64>,
    /// F_y of Eq. 12 actually produced, N.
    pub damper_yield_force: Vec<f64>,
    /// F_st of Eq. 13, N.
    pub end_stop_force: Vec<f64>,
    /// z5 - z3 in absolute terms (>= 0: cervical vertebrae in compression), m.
    pub neck_compression: Vec<f64>,
}

impl History {
    pub fn with_capacity(n: usize) -> Self {
        let v = || Vec::with_capacity(n);
        History {
            time: v(),
            floor_position: v(),
            floor_velocity: v(),
            floor_acceleration: v(),
            position: std::array::from_fn(|_| v()),
            velocity: std::array::from_fn(|_| v()),
            acceleration: std::array::from_fn(|_| v()),
            stroke: v(),
            yield_force_command: v(),
            desired_force: v(),
            damper_yield_force: v(),
            end_stop_force: v(),
            neck_compression: v(),
        }
    }

    pub fn len(&self) -> usize {
        self.time.len()
    }

    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// The CSV header of [`History::write_csv`].
    pub const CSV_HEADER: &'static str = "time_s,floor_position_m,floor_velocity_m_s,floor_acceleration_m_s2,\
seat_position_m,pelvis_position_m,upper_torso_position_m,viscera_position_m,head_position_m,\
seat_velocity_m_s,pelvis_velocity_m_s,upper_torso_velocity_m_s,viscera_velocity_m_s,head_velocity_m_s,\
seat_acceleration_m_s2,pelvis_acceleration_m_s2,upper_torso_acceleration_m_s2,viscera_acceleration_m_s2,head_acceleration_m_s2,\
stroke_m,yield_force_command_n,desired_force_n,damper_yield_force_n,end_stop_force_n,neck_compression_m";

    /// Writes every `every`-th sample as CSV (z downward positive, SI; floats in shortest
    /// round-trip form so a reader recovers the exact values).
    pub fn write_csv(&self, mut w: impl std::io::Write, every: usize) -> std::io::Result<()> {
        writeln!(w, "{}", Self::CSV_HEADER)?;
        let every = every.max(1);
        for i in (0..self.len()).step_by(every) {
            let mut row: Vec<f64> = vec![self.time[i], self.floor_position[i], self.floor_velocity[i], self.floor_acceleration[i]];
            row.extend(self.position.iter().map(|c| c[i]));
            row.extend(self.velocity.iter().map(|c| c[i]));
            row.extend(self.acceleration.iter().map(|c| c[i]));
            row.extend([
                self.stroke[i],
                self.yield_force_command[i],
                self.desired_force[i],
                self.damper_yield_force[i],
                self.end_stop_force[i],
                self.neck_compression[i],
            ]);
            let line: Vec<String> = row.iter().map(|x| format!("{x:?}")).collect();
            writeln!(w, "{}", line.join(","))?;
        }
        Ok(())
    }
}

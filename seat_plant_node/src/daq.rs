//! A run's simulated DAQ (`publish_sensors`): the rig's instruments sampled from the plant's
//! truth, published on the sensor topics as a drop tower's would deliver them.

use seat_node::sensor_wire::{self, SensorMessage};
use seat_sim::SeatSample;

use crate::settings::SensorSetup;

/// One message for a sensor topic, at its acquisition time (s).
// The readings live for one period in a Vec: boxing the large one would cost an allocation per
// sample for nothing.
#[allow(clippy::large_enum_variant)]
pub enum Reading {
    /// The light gate's impact velocity, once per run.
    Gate(seat_msgs::geometry_msgs::TwistStamped),
    Sample(SensorMessage, f64),
}

/// One run's DAQ: its setup, the physics step, and the DAQ itself once the run started.
pub struct DaqRun {
    setup: SensorSetup,
    dt: f64,
    daq: Option<seat_sensors::Daq>,
}

impl DaqRun {
    pub fn new(setup: SensorSetup, dt: f64) -> Self {
        DaqRun { setup, dt, daq: None }
    }

    /// The instruments' samples available by the state about to be written (so a controller
    /// reading them has, at state k, exactly what a rig's DAQ would have delivered by t_k); at
    /// the run's first state the light gate and the pre-trigger record first.
    pub fn readings(&mut self, sample: &SeatSample) -> Result<Vec<Reading>, String> {
        let mut out = Vec::new();
        if sample.seq == 0 || self.daq.is_none() {
            // Checked when the parameters were set; said rather than panicked on if not.
            let mut daq = seat_sensors::Daq::new(&self.setup.sensors, self.dt, sample.floor.velocity).map_err(|e| e.to_string())?;
            let rest = seat_sensors::Truth { floor_acceleration: 0.0, seat_acceleration: 0.0, stroke: self.setup.rest_stroke };
            out.push(Reading::Gate(sensor_wire::impact_velocity_message(daq.impact_velocity())));
            let pre = daq.pre_trigger(&rest);
            self.daq = Some(daq);
            out.extend(self.messages(pre));
        }
        let now = self.daq.as_mut().expect("created above").available(sample.time);
        out.extend(self.messages(now));
        Ok(out)
    }

    fn messages(&self, samples: Vec<seat_sensors::SensorSample>) -> Vec<Reading> {
        let c = &self.setup.sensors;
        let noise = [c.floor_accelerometer.noise_rms(), c.seat_accelerometer.noise_rms(), c.stroke.noise_rms()];
        samples.iter().map(|s| Reading::Sample(sensor_wire::to_message(s, noise[s.channel as usize]), s.time)).collect()
    }

    /// Feeds the DAQ the period just integrated.
    pub fn after_period(&mut self, sim: &seat_sim::Simulation) {
        let Some(daq) = self.daq.as_mut() else { return };
        for s in sim.last_period() {
            let truth =
                seat_sensors::Truth { floor_acceleration: s.floor_acceleration, seat_acceleration: s.accelerations[0], stroke: s.stroke };
            daq.step(s.step, &truth);
        }
    }
}

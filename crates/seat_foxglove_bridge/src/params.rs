//! The bridge's ROS parameters, each declared once (name, type, default, description, range), as
//! the two nodes declare theirs ([`seat_node::param_table`]). All are read at start-up: the
//! server's socket and the decimation are set up once.

use ros2_client::ParameterValue;
use seat_config::{Bound, Config, Limit};
use seat_node::param_table::{self, Defaults, Kind, Param, Values};
use seat_node::ModelKeys;

pub type Params = Vec<(String, ParameterValue)>;

/// `port`: where Foxglove connects, `ws://HOST:port` (8765, the Foxglove WebSocket default).
pub const PORT_RANGE: Limit = Limit {
    key: "port",
    unit: "",
    min: Bound::Inclusive(1.0),
    max: Bound::Inclusive(65535.0),
    description: "TCP port of the Foxglove WebSocket server (ws://HOST:port), a whole number",
};

/// `max_rate`: a browser plots a few hundred points a second per series comfortably; the loop
/// runs at up to 10 kHz.
pub const MAX_RATE_RANGE: Limit = Limit {
    key: "max_rate",
    unit: "Hz",
    min: Bound::Exclusive(0.0),
    max: Bound::Inclusive(10000.0),
    description: "most messages a second forwarded per topic (the newest waiting one is sent when its turn comes)",
};

const RESTART: Option<&str> = Some("restart the bridge to change it");

pub const PORT: Param = Param {
    name: "port",
    kind: Kind::Number(&PORT_RANGE),
    default: |_| ParameterValue::Integer(8765),
    description: "",
    start_up_only: RESTART,
};

pub const MAX_RATE: Param = Param {
    name: "max_rate",
    kind: Kind::Number(&MAX_RATE_RANGE),
    default: |_| ParameterValue::Double(200.0),
    description: "",
    start_up_only: RESTART,
};

pub const ADDRESS: Param = Param {
    name: "address",
    kind: Kind::Text,
    default: |_| ParameterValue::String("0.0.0.0".into()),
    description: "interface address the WebSocket server listens on (0.0.0.0: every interface; 127.0.0.1: this machine only)",
    start_up_only: RESTART,
};

pub const BACKGROUND_SCHEDULING: Param = Param {
    name: "background_scheduling",
    kind: Kind::Flag,
    default: |_| ParameterValue::Boolean(true),
    description: "run every thread of the bridge at nice 10, so the view yields the CPU to the loop's threads",
    start_up_only: RESTART,
};

/// Every parameter of the bridge, in declaration order.
pub const PARAMETERS: [&Param; 4] = [&PORT, &MAX_RATE, &ADDRESS, &BACKGROUND_SCHEDULING];

/// The bridge reads no model parameter.
const NO_MODEL: ModelKeys = ModelKeys::Only(&[]);

pub fn defaults() -> Params {
    param_table::defaults(&PARAMETERS, &Defaults { cfg: &Config::default(), model_config_file: "" }, NO_MODEL)
}

pub fn descriptors() -> Vec<ros2_client::parameters::ParameterDescriptor> {
    param_table::descriptors(&PARAMETERS, &Config::default(), NO_MODEL)
}

pub fn refusal(name: &str) -> Option<String> {
    param_table::refusal(&PARAMETERS, name)
}

/// What the parameters make.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    pub address: String,
    pub port: u16,
    /// Per topic, Hz.
    pub max_rate: f64,
    pub background_scheduling: bool,
}

/// The settings, or the first bad parameter named with its allowed range.
pub fn settings(p: &Params) -> Result<Settings, String> {
    let v = Values(p);
    let port = v.number(&PORT).map_err(|e| e.to_string())?;
    if port.fract() != 0.0 {
        return Err(format!("parameter `port`: {port}: allowed a whole number in [1, 65535]"));
    }
    let max_rate = v.number(&MAX_RATE).map_err(|e| e.to_string())?;
    let address = v.text(&ADDRESS).map_err(|e| e.to_string())?;
    if address.parse::<std::net::IpAddr>().is_err() {
        return Err(format!("parameter `address`: `{address}`: allowed an IPv4 or IPv6 address (0.0.0.0, 127.0.0.1, ::)"));
    }
    let background_scheduling = v.flag(&BACKGROUND_SCHEDULING).map_err(|e| e.to_string())?;
    Ok(Settings { address, port: port as u16, max_rate, background_scheduling })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with(name: &str, v: ParameterValue) -> Params {
        let mut p = defaults();
        p.iter_mut().find(|(n, _)| n == name).unwrap().1 = v;
        p
    }

    #[test]
    fn the_defaults_are_the_foxglove_port_and_200_hz() {
        let s = settings(&defaults()).unwrap();
        assert_eq!((s.port, s.max_rate, s.address.as_str()), (8765, 200.0, "0.0.0.0"));
        assert_eq!(settings(&with("port", ParameterValue::Double(9000.0))).unwrap().port, 9000);
    }

    #[test]
    fn bad_values_are_refused_naming_the_parameter_and_its_range() {
        for (name, v, says) in [
            ("port", ParameterValue::Integer(0), "[1, 65535]"),
            ("port", ParameterValue::Integer(70000), "[1, 65535]"),
            ("port", ParameterValue::Double(8765.5), "whole number"),
            ("max_rate", ParameterValue::Double(0.0), "(0, 10000] Hz"),
            ("max_rate", ParameterValue::Double(f64::NAN), "(0, 10000] Hz"),
            ("address", ParameterValue::String("localhost:1".into()), "IPv4"),
        ] {
            let e = settings(&with(name, v.clone())).unwrap_err();
            assert!(e.contains(&format!("`{name}`")) && e.contains(says), "{name} = {v:?}: {e}");
        }
        let e = settings(&with("port", ParameterValue::String("x".into()))).unwrap_err();
        assert!(e.contains("port"), "{e}");
    }
}

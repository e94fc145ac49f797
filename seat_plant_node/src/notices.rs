//! Notices for the operator from the loop's thread: sent to the node's thread (rosout) while a
//! run is attached, logged here otherwise.

use seat_loop::Level;

pub type Sender = tokio::sync::mpsc::UnboundedSender<(Level, String)>;

#[derive(Clone, Default)]
pub struct Notices(Option<Sender>);

impl Notices {
    pub fn to(sender: Sender) -> Self {
        Notices(Some(sender))
    }

    pub fn send(&self, level: Level, text: String) {
        match &self.0 {
            Some(s) => {
                let _ = s.send((level, text));
            }
            None => tracing::info!("{text}"),
        }
    }
}

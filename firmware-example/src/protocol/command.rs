//! The flight side's receive path: a frame body in, one ground-to-spacecraft command out.

use super::frame::{Frame, msg_type};
use super::movers::MoverUpdate;
use super::obstacle::ObstacleUpdate;
use super::scene::{SceneMsg, SceneUpload};
use super::start::PlanRequest;
use super::{FrameError, status};

/// A decoded ground-to-spacecraft message. A scene upload is not carried by value (that would
/// put a 0.5 KB temporary on the stack): it is decoded straight into a caller-provided
/// [`SceneMsg`] slot.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// A scene was decoded into the slot passed to [`decode_command`].
    SceneUpload,
    /// Replace obstacle `index` (or append it when `index` equals the count).
    ObstacleUpdate(ObstacleUpdate),
    /// Start planning the loaded scene.
    StartPlan(PlanRequest),
    /// The moving obstacles' places and velocities at an update: replan from there.
    MoverUpdate(MoverUpdate),
    /// Ask for a status reply.
    StatusRequest,
}

/// Decodes a frame body (already COBS-decoded) as a command. A scene upload is decoded into
/// `scene_slot`; on `Err` the slot is exactly as it was.
// Not inlined: its temporaries stay out of the caller's frame, which is on the path to the
// planner's deepest call (the firmware's stack budget).
#[inline(never)]
pub fn decode_command(body: &[u8], scene_slot: &mut SceneMsg) -> Result<Command, FrameError> {
    let frame = Frame::new_checked(body)?;
    let payload = frame.payload();
    match frame.msg_type() {
        msg_type::SCENE_UPLOAD => {
            SceneMsg::parse_into(&SceneUpload::new_checked(payload)?, scene_slot)?;
            Ok(Command::SceneUpload)
        }
        msg_type::OBSTACLE_UPDATE => Ok(Command::ObstacleUpdate(ObstacleUpdate::parse(payload)?)),
        msg_type::MOVER_UPDATE => Ok(Command::MoverUpdate(MoverUpdate::parse(payload)?)),
        msg_type::START_PLAN => Ok(Command::StartPlan(PlanRequest::parse(payload)?)),
        msg_type::STATUS_REQUEST => {
            status::parse_request(payload)?;
            Ok(Command::StatusRequest)
        }
        _ => Err(FrameError::UnknownType),
    }
}

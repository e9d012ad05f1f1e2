//! Edits of a map: the obstacles a drag moved or resized, the start, the goal. The page's
//! planning worker keeps the map it was sent and is sent only what changed each frame, so
//! that dragging a building across a city of thousands does not copy, send and read the whole
//! city every time.

use super::{Map, MapError, Obstacle, parse_json, read};
use crate::geometry::point::Point;
use crate::limits;

/// What changed in a map: obstacles replaced by their index, the start and the goal moved.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MapEdit {
    /// `(index in map.obstacles, the obstacle now there)`, applied in order.
    pub obstacles: Vec<(usize, Obstacle)>,
    /// The new start, if it moved.
    pub start: Option<Point>,
    /// The new goal, if it moved.
    pub goal: Option<Point>,
}

impl MapEdit {
    /// Parses an edit from JSON text: `{"obstacles": [[12, {"x": 10, "y": 20, "w": 5,
    /// "h": 8}]], "start": [x, y], "goal": [x, y]}`, every key optional, unknown keys, keys
    /// given twice and numbers that are not finite refused, each naming the field.
    pub fn from_json_str(text: &str) -> Result<MapEdit, MapError> {
        limits::check_input_bytes("the map edit", text.len() as u64).map_err(MapError::Limit)?;
        read::edit_from_value(&parse_json(text)?)
    }
}

impl Map {
    /// Applies `edit` to this (valid) map. Only what the edit brings can make it invalid (the
    /// area, the obstacle count and every other obstacle stay as they were), so that alone is
    /// checked, in the order [`Map::validate`] checks it, before anything changes: a bad edit
    /// changes nothing, and a city of thousands is not validated again for one moved building.
    pub fn apply(&mut self, edit: &MapEdit) -> Result<(), MapError> {
        if let Some(p) = edit.start {
            self.check_end("start", p)?;
        }
        if let Some(p) = edit.goal {
            self.check_end("goal", p)?;
        }
        let count = self.obstacles.len();
        for (index, o) in &edit.obstacles {
            if *index >= count {
                return Err(MapError::NoSuchObstacle {
                    index: *index,
                    count,
                });
            }
            if !o.is_valid() {
                o.validate(&format!("obstacles[{index}]"))?;
            }
        }
        for (index, o) in &edit.obstacles {
            self.obstacles[*index] = o.clone();
        }
        self.start = edit.start.unwrap_or(self.start);
        self.goal = edit.goal.unwrap_or(self.goal);
        Ok(())
    }
}

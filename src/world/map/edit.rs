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
    /// This map with `edit` applied and validated as a whole; `self` is left as it was, so a
    /// bad edit loses nothing.
    pub fn edited(&self, edit: &MapEdit) -> Result<Map, MapError> {
        let mut map = self.clone();
        let count = map.obstacles.len();
        for (index, o) in &edit.obstacles {
            let slot = map
                .obstacles
                .get_mut(*index)
                .ok_or(MapError::NoSuchObstacle {
                    index: *index,
                    count,
                })?;
            *slot = o.clone();
        }
        map.start = edit.start.unwrap_or(map.start);
        map.goal = edit.goal.unwrap_or(map.goal);
        map.validate()?;
        Ok(map)
    }
}

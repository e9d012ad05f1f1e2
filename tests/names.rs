//! Each request enum's `name()` is its serde name, and parsing takes it back.

use bppt::{Criterion, FlightModel, Mode, Status};
use serde::Serialize;
use std::fmt::Debug;
use std::str::FromStr;

fn serde_name<T: Serialize>(v: T) -> String {
    serde_json::to_value(v)
        .unwrap()
        .as_str()
        .unwrap()
        .to_string()
}

fn round_trips<T>(all: &[T], name: fn(T) -> &'static str)
where
    T: Copy + Serialize + FromStr + PartialEq + Debug,
    T::Err: Debug,
{
    for &v in all {
        assert_eq!(name(v), serde_name(v));
        assert_eq!(name(v).parse::<T>().unwrap(), v);
    }
}

#[test]
fn names_are_the_serde_names_and_parse_back() {
    round_trips(
        &[
            Mode::Paper,
            Mode::Certified,
            Mode::Prm,
            Mode::Rrt,
            Mode::RrtConnect,
        ],
        Mode::name,
    );
    round_trips(
        &[Criterion::Nearest, Criterion::CloserOfTwo],
        Criterion::name,
    );
    round_trips(&[FlightModel::Eq9, FlightModel::Eq10], FlightModel::name);
    for s in [
        Status::Found,
        Status::NoPath,
        Status::InvalidStart,
        Status::InvalidGoal,
    ] {
        assert_eq!(s.name(), serde_name(s));
    }
    assert_eq!("eq4".parse::<Criterion>().unwrap(), Criterion::CloserOfTwo);
    assert_eq!(
        "fast".parse::<Mode>().unwrap_err(),
        "mode must be one of paper, certified, prm, rrt, rrt_connect, got 'fast'"
    );
}

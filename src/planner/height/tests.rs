//! The leaves' proven arc lengths and boxes, and the design's refusal near an end.

use super::lift::{self, Layout, Need, Roof};
use crate::curve::bezier::{BezierSpan, de_casteljau};
use crate::curve::pieces::bezier_length;
use crate::geometry::point::Point;
use crate::geometry::rect::Rect;

fn arc() -> Vec<BezierSpan> {
    let p = |x, y| Point::new(x, y);
    vec![
        BezierSpan::new(&[p(0.0, 0.0), p(20.0, 0.0), p(40.0, 30.0), p(60.0, 30.0)]),
        BezierSpan::new(&[p(60.0, 30.0), p(80.0, 30.0), p(90.0, 10.0), p(100.0, 0.0)]),
    ]
}

#[test]
fn each_leaf_holds_its_part_of_the_curve_between_its_proven_arc_lengths() {
    let spans = arc();
    let (leaves, length) = lift::leaves(&spans);
    assert!((length - spans.iter().map(|b| bezier_length(b)).sum::<f64>()).abs() < 1e-12);
    // Dense points with their arc length by a fine polyline: each lies in some leaf's box
    // whose proven arc lengths hold its own.
    let (mut s, mut start) = (0.0, 0.0);
    for b in &spans {
        let n = 4000;
        let mut last = b[0];
        for i in 0..=n {
            let q = de_casteljau(b, i as f64 / n as f64);
            s += q.distance(last);
            last = q;
            let held = leaves.iter().any(|l| {
                l.bbox.inflate(1e-9).contains(q) && l.s_lo <= s + 1e-9 && s <= l.s_hi + 1e-4
            });
            assert!(held, "point {q:?} at s = {s} in no leaf");
        }
        start += bezier_length(b);
        assert!((s - start).abs() < 1e-3);
    }
}

#[test]
fn a_roof_at_the_start_is_blamed_and_one_in_the_middle_is_flown_over() {
    let roof = |x0, index| Roof {
        rect: Rect {
            x0,
            y0: -5.0,
            x1: x0 + 10.0,
            y1: 5.0,
        },
        height: 30.0,
        level: 35.0,
        index,
    };
    let roofs = [roof(-2.0, 0), roof(45.0, 1)];
    let need = |s_lo, s_hi, roof| Need { s_lo, s_hi, roof };
    let layout = Layout {
        spacing: 5.0,
        up: 0.5,
        down: 0.5,
    };
    let near = [need(0.0, 8.0, 0), need(45.0, 55.0, 1)];
    assert_eq!(
        lift::design(100.0, 20.0, &near, &roofs, layout),
        Err(vec![0])
    );
    let h = lift::design(100.0, 20.0, &near[1..], &roofs, layout).unwrap();
    assert_eq!(lift::certify(&h, &near[1..], &roofs).unwrap(), Some(5.0));
    assert_eq!((h.eval(0.0), h.eval(100.0)), (20.0, 20.0));
    // The ramps keep the layout's slope exactly (control polygon slopes at the Greville points).
    let b = h.bounds(0.0, 100.0);
    assert!(b.slope_hi <= 0.5 + 1e-12 && b.slope_lo >= -0.5 - 1e-12);
}

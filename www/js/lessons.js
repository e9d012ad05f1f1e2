//! The page's explanations, in its own words: a first-steps guide for a newcomer, and for each
//! step of B-PPT (paper §2, Steps 1 to 9) and the flight (§3) a few sentences, the equation it
//! uses and the terms it needs. Opened from the caption ("Explain this step").

/** What to do first, for someone who has never seen the page. */
export const FIRST_STEPS = `
<ol>
  <li><strong>Look at the map.</strong> Grey blocks are buildings, <b class="c-start">S</b> is the start, <b class="c-goal">G</b> the goal. The orange curve is the path the planner found; it is planned again by itself after every change.</li>
  <li><strong>Press Play</strong> under the map to watch the algorithm build that curve step by step, or click a step (3 to 9, Flight) to jump to it. <em>Explain this step</em> under the caption says what is happening and which equation of the paper it uses.</li>
  <li><strong>Change something</strong>: drag a building, the start or the goal (on a phone, switch on <em>Edit map</em> first), or change the seed or <var>L</var> in Parameters. Watch the curve follow.</li>
  <li><strong>Compare and repeat</strong>: <em>Compare two runs</em> puts two parameter sets side by side on this map; <em>Run many seeds</em> shows how often each one succeeds.</li>
</ol>`;

/** The terms the steps use, defined once. */
export const TERMS = {
  delta: ['Δ (discretization step)', 'The grid spacing in metres. Random positions lie on a Δ grid, and the finished curve is checked at points Δ apart along it.'],
  checkpoint: ['Check point', 'A point on the curve where the planner tests for a collision. They are spaced Δ apart by arc length, so a building corner thinner than Δ can fall between two of them.'],
  clamped: ['Clamped B-spline', 'A B-spline whose first and last knots are repeated degree + 1 times, so the curve starts exactly at the first control point (the start) and ends exactly at the last (the goal), leaving along the first and arriving along the last edge of the control polygon.'],
  control: ['Control point, control polygon', 'The points the curve is built from; the curve follows the polygon that joins them but only touches its ends. Each stretch of curve depends on degree + 1 neighbouring control points (local support).'],
  margin: ['Margin', 'Certified mode only: every building is grown by this many metres before planning, so the curve keeps at least this distance from walls.'],
  curvature: ['Curvature bound', 'A UAV flying at speed v with at most u of turn rate can follow a curve of curvature κ only where κ · v ≤ u, that is where the turn radius 1/κ is at least v / u.'],
};

const term = (key) => `<dt>${TERMS[key][0]}</dt><dd>${TERMS[key][1]}</dd>`;

/** One explanation per step id of the timeline (see animation.js STEP_CHIPS), plus 1-2. */
export const STEP_LESSONS = {
  '1-2': {
    title: 'Steps 1 and 2: start, goal and their collision check',
    text: 'The planner reads the start and the goal (Step 1) and checks that neither lies inside a building (Step 2). If one does, there is nothing to plan: the page rings the point and says which building is in the way. Move the marker onto open ground.',
    terms: [],
  },
  '3': {
    title: 'Step 3: random positions',
    text: 'L positions are drawn at random over the whole area, on a grid of spacing Δ. Some of them land inside buildings: that is expected, Step 4 sorts them out. With sub-area positions M > 0 (the paper\'s §4, Fig. 13), M more are drawn in a box around each building that blocks the straight line from start to goal, where a path is hardest to find. The seed fixes the draw: the same seed gives the same positions, on every computer.',
    eq: 'p = (x, y) with x, y multiples of Δ, 0 ≤ x ≤ width, 0 ≤ y ≤ height',
    terms: ['delta'],
  },
  '4': {
    title: 'Step 4: collision check of the positions',
    text: 'Every position is tested against every building. Those inside a building are rejected (red); the free ones (blue) are the only candidates for the path. A building lower than the flight altitude does not block anything.',
    eq: 'F = C \\ O: the free space is the area C without the obstacles O',
    terms: [],
  },
  '5': {
    title: 'Step 5: the chain (selection criterion)',
    text: 'From the start, the planner picks the next position by a rule, then the next from there, until it reaches the goal. Eq. (3) takes the nearest free position not used yet; eq. (4) looks at the two nearest and keeps the one closer to the goal. As printed, nothing makes the next position closer to the goal, so the chain can wander away and double back (a turn almost in place that no UAV can fly); it ends once the goal is the nearest. The project\'s progress reading (Readings, under the parameters) only lets the chain move closer to the goal, a third as long. Either way the chain is greedy: it never looks back, which is why it can run into a dead end. In certified mode this step is replaced: the free positions are joined into a roadmap (as in PRM) and the shortest path through it is taken, then shortened where a straight line is clear.',
    eq: 'eq. (3): N<sub>c</sub> = { c̃ ∈ N | D(c, c̃) = mindist }<br>eq. (4): N<sub>c</sub> = { {c̃<sub>1</sub>, c̃<sub>2</sub>} ∈ N | D(c<sub>k</sub>, c̃<sub>1</sub>) &lt; D(c<sub>k</sub>, c̃<sub>2</sub>) }, D the Euclidean distance, c<sub>k</sub> the goal',
    terms: [],
  },
  '6': {
    title: 'Step 6: the B-spline curve',
    text: 'The chain\'s positions become the control points of a clamped uniform B-spline of degree k (3, cubic, as in the paper). Each point of the curve is a weighted average of k + 1 neighbouring control points; the weights are the basis functions B, which are smooth bumps that always add up to 1. So the curve is smooth, follows the chain loosely, and starts and ends exactly at start and goal.',
    eq: 'eq. (6)/(7): s(t) = Σ<sub>j</sub> p<sub>j</sub> B<sub>j</sub><sup>k</sup>(t), with the cubic basis of eq. (5), e.g. B(t) = (4 − 6t² + 3t³) / 6 for 0 &lt; t ≤ 1',
    terms: ['control', 'clamped'],
  },
  '7': {
    title: 'Step 7: checking the curve',
    text: 'The curve is sampled at check points Δ apart along its length, and each one is tested against the buildings. Red diamonds are check points inside a building. If there are none, the curve is accepted (Step 9). Between two check points the curve is not tested in paper mode, so it can still clip a corner; the page checks the whole curve afterwards and says so. The certified mode tests the whole curve, not just points.',
    eq: 'check points s(t<sub>i</sub>) with arc length between neighbours = Δ',
    terms: ['checkpoint', 'delta'],
  },
  '8': {
    title: 'Step 8: removing control points',
    text: 'For each colliding check point, the control point that pulls that stretch of curve into the building most (the largest basis weight there) is removed, circled on the map. With fewer control points the curve is fitted again (back to Step 6) and checked again (Step 7). This repeats until the curve is clear, or nothing is left to remove and the run fails.',
    eq: 'remove p<sub>j</sub> with the largest B<sub>j</sub><sup>k</sup>(t<sub>hit</sub>), then refit eq. (7)',
    terms: ['control'],
  },
  '9': {
    title: 'Step 9: the end',
    text: 'The curve that passed the check is the path. The result panel gives its length, the largest curvature κ (how sharply it turns; 1/κ is the tightest turn radius) and whether it is clear between the check points too. A warning ring marks where a paper-mode curve cuts a building between two check points.',
    eq: 'κ(t) = |s′ × s″| / |s′|³, turn radius r = 1 / κ',
    terms: ['curvature', 'margin'],
  },
  fly: {
    title: 'Flight: the UAV follows the curve',
    text: 'The paper\'s §3 flies the path with a simple UAV model at constant speed and height: the position moves along the heading ψ at speed v, and the heading turns at the commanded rate u, which is limited. Where the curve turns tighter than the UAV can (κ v > u), the UAV flies wide; the page shows the flown track beside the curve and marks a collision of the track if there is one. A slower speed or a gentler curve fixes it. The UAV model menu also offers eq. (9), an autopilot that turns the heading towards a course command, and eq. (8), the paper\'s six-variable model, whose autopilot also brings the speed and the height to their commands (v̇ = α<sub>v</sub> (v<sup>c</sup> − v), ḧ = −α<sub>ḣ</sub> ḣ + α<sub>h</sub> (h<sup>c</sup> − h)): it starts at 0.8 v<sup>c</sup> and 5 m low, and the speed and height plots show both settle.',
    eq: 'eq. (10): ẋ = v cos ψ, ẏ = v sin ψ, ψ̇ = u, with |u| ≤ u<sub>max</sub>',
    terms: ['curvature'],
  },
};

/** The explanation of step `id` as HTML. */
export function lessonHtml(id) {
  const l = STEP_LESSONS[id] || STEP_LESSONS['1-2'];
  const eq = l.eq ? `<p class="eq" aria-label="Equation">${l.eq}</p>` : '';
  const terms = l.terms.length ? `<dl class="terms">${l.terms.map(term).join('')}</dl>` : '';
  return `<h3>${l.title}</h3><p>${l.text}</p>${eq}${terms}`;
}

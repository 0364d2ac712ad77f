; Proof obligation X8-CELLS (proofs/work-bound.md, step 1): along one axis, a
; closed interval [a, a + w] widened by a rounding slop s < e / 2 on each
; side meets at most floor(w / e) + 3 of the closed grid intervals
; [k e, (k + 1) e]. The cells of edge e meeting a box are the products of
; the axes' intervals, so a membership shape whose diameter is d meets at
; most (floor(d / e) + 3)^3 minimum cells, and since the leaves are
; disjoint unions of minimum cells (Lemma 2 of octree-completeness.md), at
; most that many leaves: `Index::SceneWork` (src/core/index/index.cpp).
; The met k run from ceil((a - s) / e) - 1 to floor((a + w + s) / e); the
; query asks for more than floor(w / e) + 3 of them.
; Assumption A-SLOP: a cell the conservative cell test accepts meets the
; shape's bounding box widened by less than e / 2, and the box's extent is at
; most the diameter (tests: unit:bounds contain the primitive, and the
; counting test, whose scene bound uses this count).
; Query, expected unsat.
(set-logic QF_NIRA)
(declare-const a Real) (declare-const w Real) (declare-const s Real) (declare-const e Real)
(declare-const lo Int) (declare-const hi Int) (declare-const q Int)
(assert (> e 0))
(assert (>= w 0))
(assert (and (>= s 0) (< (* 2 s) e)))
; lo: the smallest k with (k + 1) e >= a - s; hi: the largest with k e <= a + w + s
(assert (>= (* (+ lo 1) e) (- a s)))
(assert (< (* lo e) (- a s)))
(assert (<= (* hi e) (+ a w s)))
(assert (> (* (+ hi 1) e) (+ a w s)))
; q = floor(w / e)
(assert (<= (* q e) w))
(assert (> (* (+ q 1) e) w))
(assert (> (+ (- hi lo) 1) (+ q 3)))
(check-sat)

; Negative control of work_bound_cells: floor(w / e) + 2, the count without
; the rounding slop, fails once the slop is allowed (an interval that ends
; just short of a grid line reaches over it). Expected sat.
(set-logic QF_NIRA)
(declare-const a Real) (declare-const w Real) (declare-const s Real) (declare-const e Real)
(declare-const lo Int) (declare-const hi Int) (declare-const q Int)
(assert (> e 0))
(assert (>= w 0))
(assert (and (>= s 0) (< (* 2 s) e)))
(assert (>= (* (+ lo 1) e) (- a s)))
(assert (< (* lo e) (- a s)))
(assert (<= (* hi e) (+ a w s)))
(assert (> (* (+ hi 1) e) (+ a w s)))
(assert (<= (* q e) w))
(assert (> (* (+ q 1) e) w))
(assert (> (+ (- hi lo) 1) (+ q 2)))
(check-sat)

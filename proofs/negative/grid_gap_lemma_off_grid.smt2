; Negative control of grid_gap_lemma (1): faces off the grid (real instead of
; integer multiples of e): disjoint leaves can be closer than e. Expected sat.
(set-logic QF_LRA)
(declare-const a Real) (declare-const m Real) (declare-const b Real) (declare-const n Real)
(assert (and (>= m 1) (>= n 1)))
(assert (or (< (+ a m) b) (< (+ b n) a)))
(assert (not (or (>= (- b (+ a m)) 1) (>= (- a (+ b n)) 1))))
(check-sat)

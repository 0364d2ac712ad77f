; Negative control of speed_bound_chain (1b): with an axis that is not a unit
; vector (|a|^2 = 4: a joint axis the code forgot to normalize) the revolute
; term can exceed |dq| R. Expected sat.
(set-logic QF_NRA)
(declare-const R Real) (declare-const nc Real) (declare-const nr Real) (declare-const p Real)
(assert (and (>= R 0) (>= nr 0) (<= nr (* R R)) (= nc (- (* 4 nr) (* p p)))))
(assert (> nc (* R R)))
(check-sat)

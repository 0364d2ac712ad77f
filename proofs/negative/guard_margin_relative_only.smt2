; Negative control of guard_margin: the guard of octoguard before this
; obligation, a relative margin only (dc <= e (1 - 1e-12)), lets an exact
; displacement above e through when the absolute rounding eta of the box
; vertices exceeds 1e-12 e (a minimum edge of a millimetre in a workspace of
; several metres). Expected sat.
(set-logic QF_LRA)
(declare-const e Real) (declare-const d Real) (declare-const dc Real) (declare-const eta Real)
(assert (and (> e 0) (>= d 0) (>= eta 0)))
(assert (<= (- dc d) (+ (* (/ 1 1000000000000000) d) eta)))
(assert (<= (- d dc) (+ (* (/ 1 1000000000000000) d) eta)))
(assert (<= dc (* (/ 999999999999 1000000000000) e)))
(assert (> d e))
(check-sat)

; Negative control of displacement_lemma (1c): with the parameter t no longer
; in [0, 1] (an extrapolation past the segment's end), the displacement can
; exceed both end values. Expected sat.
(set-logic QF_NRA)
(declare-const t Real) (declare-const na Real) (declare-const nb Real) (declare-const p Real)
(assert (and (>= t 0) (<= t 2) (>= na 0) (>= nb 0) (<= (* 2 p) (+ na nb))))
(define-fun nt () Real (+ (* (- 1 t) (- 1 t) na) (* 2 t (- 1 t) p) (* t t nb)))
(assert (> nt na))
(assert (> nt nb))
(check-sat)

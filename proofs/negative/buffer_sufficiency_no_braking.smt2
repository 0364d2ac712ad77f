; Negative control of buffer_sufficiency (1): a buffer without the stopping
; term (S = v (T_l + T + T_si) + Z, no v T_b) does not warn in time. Expected sat.
(set-logic QF_NRA)
(declare-const v Real) (declare-const T Real) (declare-const Tl Real) (declare-const Tsi Real)
(declare-const Tb Real) (declare-const Z Real) (declare-const ts Real) (declare-const s Real)
(declare-const Ds Real) (declare-const Dm Real)
(define-fun S () Real (+ (* v (+ Tl T Tsi)) Z))
(assert (and (> v 0) (> T 0) (>= Tl 0) (>= Tsi 0) (>= Tb 0) (>= Z 0)
             (<= (- ts (+ Tl Tsi Tb) T) s) (<= s (- ts (+ Tl Tsi Tb)))))
(assert (<= Ds (* v (- ts s))))
(assert (<= Dm (+ Ds Z)))
(assert (not (and (<= Dm S) (<= (+ s Tl Tsi Tb) ts))))
(check-sat)

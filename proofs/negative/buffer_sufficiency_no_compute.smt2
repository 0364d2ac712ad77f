; Negative control of buffer_sufficiency (1): a buffer without the compute
; budget (S = v (T_l + T + T_si) + v T_b + Z, no v T_c) does not warn in time
; once the check of a sample may take T_c > 0 (M6). Expected sat.
(set-logic QF_NRA)
(declare-const v Real) (declare-const T Real) (declare-const Tl Real) (declare-const Tc Real) (declare-const Tsi Real)
(declare-const Tb Real) (declare-const Z Real) (declare-const ts Real) (declare-const s Real)
(declare-const Ds Real) (declare-const Dm Real)
(define-fun S () Real (+ (* v (+ Tl T Tsi)) (* v Tb) Z))
(assert (and (> v 0) (> T 0) (>= Tl 0) (> Tc 0) (<= Tc T) (>= Tsi 0) (>= Tb 0) (>= Z 0)
             (<= (- ts (+ Tl Tc Tsi Tb) T) s) (<= s (- ts (+ Tl Tc Tsi Tb)))))
(assert (<= Ds (* v (- ts s))))
(assert (<= Dm (+ Ds Z)))
(assert (not (and (<= Dm S) (<= (+ s Tl Tc Tsi Tb) ts))))
(check-sat)

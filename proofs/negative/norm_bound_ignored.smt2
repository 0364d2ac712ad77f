; NEGATIVE CONTROL of P-G2 step (2): dividing by 1 instead of K = 1 + 8u,
; i.e. trusting the computed n to be exactly unit when |n| may reach 1 + 8u,
; does not give a lower bound. Expect sat.
(set-logic QF_NRA)
(declare-const N Real) (declare-const V Real) (declare-const s Real) (declare-const g Real)
(define-fun K () Real (+ 1.0 (/ 8.0 9007199254740992.0)))
(assert (>= V 0.0))
(assert (>= N 0.0))
(assert (<= N (* K K)))
(assert (>= (* N V) (* s s)))
(assert (>= s g))
(assert (> g 0.0))
(assert (< V (* g g)))
(check-sat)

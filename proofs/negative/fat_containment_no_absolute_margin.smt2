; Negative control of fat_containment: the containment test without the
; absolute rounding eta of a displacement (cc <= fl(fl(R - r) k)) lets a
; shape reach outside its membership shape by up to eta, when the margin is
; within eta of the displacement (box vertices rounded in a workspace of
; several metres). Expected sat.
(set-logic QF_NRA)
(declare-const c Real) (declare-const cc Real) (declare-const eta Real)
(declare-const R Real) (declare-const r Real)
(declare-const e0 Real) (declare-const e1 Real) (declare-const e2 Real)
(define-fun u () Real (/ 1 9007199254740992))
(define-fun small ((e Real)) Bool (and (<= (- u) e) (<= e u)))
(assert (and (>= c 0) (>= cc 0) (>= eta 0) (>= r 0) (>= R r)))
(assert (and (small e0) (small e1) (small e2)))
(assert (<= (- cc c) (+ (* (/ 1 1000000000000000) c) eta)))
(assert (<= (- c cc) (+ (* (/ 1 1000000000000000) c) eta)))
(define-fun k () Real (* (- 1 (/ 1 1000000000000)) (+ 1 e0)))
(assert (<= cc (* (* (* (- R r) (+ 1 e1)) k) (+ 1 e2))))
(assert (> (+ c r) R))
(check-sat)

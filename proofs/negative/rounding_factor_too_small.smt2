; NEGATIVE CONTROL of P-G2b: a safety factor of (1 - 2u) instead of (1 - 16u) is not enough; expect sat.
; Proof obligation P-G2b (proofs/distance-bounds.md, step 3, rounding): the
; value the code returns, lo = fl(fl(gt - err) * (1 - 16u)), never exceeds
; g / K when |gt - g| <= err and K <= 1 + 8u. Each fl() is modelled as an
; exact result times (1 + d) with |d| <= u. Expect unsat.
(set-logic QF_NRA)
(declare-const g Real) (declare-const gt Real) (declare-const err Real)
(declare-const K Real) (declare-const d1 Real) (declare-const d2 Real)
(define-fun u () Real (/ 1.0 9007199254740992.0))
(assert (>= err 0.0))
(assert (<= (- gt g) err))
(assert (<= (- g gt) err))
(assert (and (>= K 1.0) (<= K (+ 1.0 (* 8.0 u)))))
(assert (and (<= d1 u) (>= d1 (- u)) (<= d2 u) (>= d2 (- u))))
(assert (> (- gt err) 0.0))
; lo > g / K, i.e. lo * K > g
(assert (> (* (* (* (- gt err) (+ 1.0 d1)) (- 1.0 (* 2.0 u))) (+ 1.0 d2) K) g))
(check-sat)

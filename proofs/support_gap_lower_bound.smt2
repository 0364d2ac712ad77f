; Proof obligation P-G2 (proofs/distance-bounds.md, step 3): the support gap
; along any vector n, divided by a bound K >= |n|, is a lower bound of the
; distance between the two sets. With v = y - x for x in A, y in B, the gap g
; satisfies g <= n.v for every such pair; we show |v| >= g / K when g > 0.
; Two queries, each expected unsat:
;  (1) Lagrange's identity |n|^2 |v|^2 - (n.v)^2 = sum_{i<j} (n_i v_j - n_j v_i)^2,
;      so |n|^2 |v|^2 >= (n.v)^2 (Cauchy-Schwarz);
;  (2) from N = |n|^2 <= K^2, N V >= s^2, s = n.v >= g > 0 and V >= 0, it
;      follows V K^2 >= g^2, i.e. |v| >= g / K.
; K = 1 + 8u, u = 2^-53, is the bound the code uses for the computed |n|.
(set-logic QF_NRA)
(declare-const n1 Real) (declare-const n2 Real) (declare-const n3 Real)
(declare-const v1 Real) (declare-const v2 Real) (declare-const v3 Real)
(push)
(define-fun N () Real (+ (* n1 n1) (* n2 n2) (* n3 n3)))
(define-fun V () Real (+ (* v1 v1) (* v2 v2) (* v3 v3)))
(define-fun s () Real (+ (* n1 v1) (* n2 v2) (* n3 v3)))
(define-fun c12 () Real (- (* n1 v2) (* n2 v1)))
(define-fun c13 () Real (- (* n1 v3) (* n3 v1)))
(define-fun c23 () Real (- (* n2 v3) (* n3 v2)))
(assert (not (= (- (* N V) (* s s)) (+ (* c12 c12) (* c13 c13) (* c23 c23)))))
(check-sat)
(pop)
(push)
(declare-const N Real) (declare-const V Real) (declare-const s Real) (declare-const g Real)
(define-fun K () Real (+ 1.0 (/ 8.0 9007199254740992.0)))
(assert (>= V 0.0))
(assert (>= N 0.0))
(assert (<= N (* K K)))
(assert (>= (* N V) (* s s)))
(assert (>= s g))
(assert (> g 0.0))
(assert (< (* V K K) (* g g)))
(check-sat)
(pop)

; Proof obligation K2 (docs/safety-buffer.md, "The speed bound"): a point p
; carried by a serial chain moves at |v_p| <= sum_rev |dq_i| R_i +
; sum_prism |dq_i|, where R_i bounds |p - o_i|.
; Code: `JointReach`, `DerivedSpeedBound` (src/core/monitor/robot.cpp).
; Assumption A-REACH (test: unit:K2: the derived speed bound holds under
; finite differences): R_i bounds |p - o_i| over every configuration.
; The chain's velocity is v_p = sum_rev dq_i (a_i x (p - o_i)) + sum_prism
; dq_i a_i with unit axes a_i. Queries, each expected unsat:
;  (1) a revolute term: |a| = 1, |r| <= R => |a x r|^2 <= R^2 (Lagrange:
;      |a x r|^2 = |a|^2 |r|^2 - (a.r)^2), so |dq (a x r)| <= |dq| R;
;  (2) a prismatic term: |dq a| = |dq| for |a| = 1 (|dq a|^2 = dq^2);
;  (3) the sum: |u| <= A and |v| <= B => |u + v| <= A + B (Cauchy-Schwarz
;      u.v <= |u||v|, by Lagrange's identity), applied once per joint along the
;      chain (induction on the number of joints: written proof).
(set-logic QF_NRA)
(declare-const a1 Real) (declare-const a2 Real) (declare-const a3 Real)
(declare-const r1 Real) (declare-const r2 Real) (declare-const r3 Real)
(declare-const R Real) (declare-const q Real)
(define-fun Na () Real (+ (* a1 a1) (* a2 a2) (* a3 a3)))
(define-fun Nr () Real (+ (* r1 r1) (* r2 r2) (* r3 r3)))
(define-fun ar () Real (+ (* a1 r1) (* a2 r2) (* a3 r3)))
(define-fun c1 () Real (- (* a2 r3) (* a3 r2)))
(define-fun c2 () Real (- (* a3 r1) (* a1 r3)))
(define-fun c3 () Real (- (* a1 r2) (* a2 r1)))
(define-fun Nc () Real (+ (* c1 c1) (* c2 c2) (* c3 c3)))
; (1a) Lagrange's identity for the cross product
(push)
(assert (not (= Nc (- (* Na Nr) (* ar ar)))))
(check-sat)
(pop)
; (1b) |a x r|^2 <= R^2, from (1a) in abstract quantities
(push)
(declare-const nc Real) (declare-const nr Real) (declare-const p Real)
(assert (and (>= R 0) (>= nr 0) (<= nr (* R R)) (= nc (- nr (* p p)))))  ; |a| = 1
(assert (> nc (* R R)))
(check-sat)
(pop)
; (2) a prismatic joint's contribution has speed |dq|
(push)
(assert (= Na 1))
(assert (not (= (+ (* q a1 q a1) (* q a2 q a2) (* q a3 q a3)) (* q q))))
(check-sat)
(pop)
; (3) the triangle inequality, in abstract quantities (u.v)^2 <= |u|^2 |v|^2
; (Lagrange's identity, as in support_gap_lower_bound.smt2 (1))
(push)
(declare-const nu Real) (declare-const nv Real) (declare-const uv Real) (declare-const A Real) (declare-const B Real)
(assert (and (>= A 0) (>= B 0) (>= nu 0) (>= nv 0) (<= nu (* A A)) (<= nv (* B B)) (<= (* uv uv) (* nu nv))))
(assert (> (+ nu (* 2 uv) nv) (* (+ A B) (+ A B))))
(check-sat)
(pop)

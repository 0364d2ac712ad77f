; Proof obligation MON-BUF (docs/safety-buffer.md): the buffer derived from
; speed and latency, S = v (T_l + T + T_c + T_si) + v T_b + Z (reaction, stopping,
; uncertainty: the robot side of ISO/TS 15066), warns of every contact in
; time for the robot to stand still before it.
; Model: D(t) is the true distance between a moving primitive and an obstacle,
; with |D(t) - D(t')| <= v |t - t'| (the speed bound, checked at run time:
; speed-bound events); the monitor checks samples taken every T, each seen
; T_l after it is taken and checked within the compute budget T_c of that
; (M6: a later check raises a deadline event, which stops the robot); the
; stop command reaches the robot T_si after the check; the robot stands
; still T_b after that. The modelled distance differs
; from the true one by at most Z. A moving primitive is extended by S and a
; static one not at all, so the check reports the pair when the modelled
; distance is <= S (moving-moving: <= 2 S, each mover moving at most v).
; Code: `DeriveSafetyBudget` (src/core/monitor/safety.cpp), the extension
; rule of the index (src/core/index/index.cpp).
; Assumptions A-BUF (test: unit:safety budget follows docs/safety-buffer.md):
; the buffer is S for the largest v; A-EXT (unit:extension rule: moving
; primitives carry the full buffer, static ones none).
; Claim: for a contact at t* (D(t*) = 0) there is a sample s with
; t* - (T_l + T_c + T_si + T_b) - T <= s <= t* - (T_l + T_c + T_si + T_b)
; (samples every T, monitoring running since before), the check of s reports
; the pair, and the robot stands still by s + T_l + T_c + T_si + T_b <= t*. Queries, each expected unsat:
;  (1) moving-static: the modelled distance at s is <= S;
;  (2) moving-moving: relative speed <= 2 v, modelled error <= 2 Z: <= 2 S.
(set-logic QF_NRA)
(declare-const v Real) (declare-const T Real) (declare-const Tl Real) (declare-const Tc Real) (declare-const Tsi Real)
(declare-const Tb Real) (declare-const Z Real) (declare-const ts Real) (declare-const s Real)
(declare-const Ds Real) (declare-const Dm Real)
(define-fun S () Real (+ (* v (+ Tl T Tc Tsi)) (* v Tb) Z))
(define-fun timing () Bool (and (> v 0) (> T 0) (>= Tl 0) (>= Tc 0) (<= Tc T) (>= Tsi 0) (>= Tb 0) (>= Z 0)
                                (<= (- ts (+ Tl Tc Tsi Tb) T) s) (<= s (- ts (+ Tl Tc Tsi Tb)))))
(push)
(assert timing)
(assert (<= Ds (+ 0 (* v (- ts s)))))          ; D(s) <= D(t*) + v (t* - s), D(t*) = 0
(assert (<= Dm (+ Ds Z)))                      ; modelled distance within Z of the true one
(assert (not (and (<= Dm S) (<= (+ s Tl Tc Tsi Tb) ts))))
(check-sat)
(pop)
(push)
(assert timing)
(assert (<= Ds (* (* 2 v) (- ts s))))          ; both move: relative speed <= 2 v
(assert (<= Dm (+ Ds (* 2 Z))))
(assert (not (<= Dm (* 2 S))))
(check-sat)
(pop)

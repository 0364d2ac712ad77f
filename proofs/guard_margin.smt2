; Proof obligation X4-M (proofs/octree-completeness.md, "When the assumption
; fails"): a computed displacement that passes the speed guard means the
; exact displacement is at most the minimum edge e, so the theorem's
; hypothesis delta <= e holds whenever the incremental update runs.
; Code: `GuardBound` (src/core/index/index.cpp): e (1 - 1e-12) - eta with
; eta = kDisplacementAbsError * L (include/octoguard/core/index.h), L the
; largest coordinate magnitude of the root; `Displacement`
; (src/core/geometry/distance.cpp).
; Assumption A-DISP-ERR (test: unit:A-DISP Displacement is the largest
; core-vertex displacement plus the radius change, and bounds every point):
; |computed - exact| <= 1e-15 exact + eta (the rounding of the box vertices
; is absolute, of the order of ulp(L), and does not cancel between two poses).
; Query, expected unsat.
(set-logic QF_LRA)
(declare-const e Real) (declare-const d Real) (declare-const dc Real) (declare-const eta Real)
(assert (and (> e 0) (>= d 0) (>= eta 0)))
(assert (<= (- dc d) (+ (* (/ 1 1000000000000000) d) eta)))
(assert (<= (- d dc) (+ (* (/ 1 1000000000000000) d) eta)))
(assert (<= dc (- (* (/ 999999999999 1000000000000) e) eta)))   ; the guard passed
(assert (> d e))
(check-sat)

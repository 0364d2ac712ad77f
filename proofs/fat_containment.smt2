; Proof obligation X2-F (proofs/octree-completeness.md, "Enlarged
; memberships"): the index's containment test, passed, means the shape S lies
; inside its membership shape F, so a leaf that holds F holds every leaf S
; meets. Both are swept spheres of one kind: S = core_S + r, F = core_F + R,
; and every point of core_S is within the exact core displacement c of
; core_F (Displacement's vertex lemma, displacement_lemma.smt2), so S is
; inside F when c + r <= R.
; Code: `Index::Impl::FatHolds` (src/core/index/index.cpp): the test
; cc <= fl(fl(fl(R - r) k) - eta), k = fl(1 - 1e-12), eta = kDisplacementAbsError * L,
; cc the computed `CoreDisplacement` (src/core/geometry/distance.cpp).
; Assumption A-DISP-ERR (test: unit:A-DISP Displacement is the largest
; core-vertex displacement plus the radius change, and bounds every point):
; |cc - c| <= 1e-15 c + eta. Each floating-point operation has a relative
; error of at most u = 2^-53 (no underflow: the radii are at least 0 and at
; most 1e4 m, the margin at least 1e-9 m).
; Query, expected unsat.
(set-logic QF_NRA)
(declare-const c Real) (declare-const cc Real) (declare-const eta Real)
(declare-const R Real) (declare-const r Real)
(declare-const e0 Real) (declare-const e1 Real) (declare-const e2 Real) (declare-const e3 Real)
(define-fun u () Real (/ 1 9007199254740992))
(define-fun small ((e Real)) Bool (and (<= (- u) e) (<= e u)))
(assert (and (>= c 0) (>= cc 0) (>= eta 0) (>= r 0) (>= R r)))
(assert (and (small e0) (small e1) (small e2) (small e3)))
(assert (<= (- cc c) (+ (* (/ 1 1000000000000000) c) eta)))
(assert (<= (- c cc) (+ (* (/ 1 1000000000000000) c) eta)))
(define-fun k () Real (* (- 1 (/ 1 1000000000000)) (+ 1 e0)))
(define-fun room () Real (* (- (* (* (* (- R r) (+ 1 e1)) k) (+ 1 e2)) eta) (+ 1 e3)))
(assert (<= cc room))                       ; the test passed
(assert (> (+ c r) R))                      ; yet S reaches outside F
(check-sat)

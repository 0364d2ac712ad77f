; Proof obligation X3-L2 (proofs/octree-completeness.md, Lemma 2): two closed
; leaves with faces on the grid origin + e Z that do not intersect are
; separated along some axis by a gap of at least e.
; Units: lengths in minimum edges (e = 1) from the origin, so every face is
; an integer. Code: the leaves of `detail::Octree` (src/core/index/octree.cpp).
; Assumption A-GRID (test: unit:A-GRID every leaf of the octree lies on the
; dyadic grid of the minimum edge): every leaf's low corner is origin + e k
; (k integer) and its edge a power-of-two multiple of e.
; Queries, each expected unsat:
;  (1) one axis: [a, a + m] and [b, b + n] (m, n >= 1) disjoint => gap >= 1;
;  (2) three axes: boxes that do not intersect are disjoint along some axis
;      (closed boxes intersect iff every axis' intervals do).
(set-logic QF_LIRA)
(declare-const a Int) (declare-const m Int) (declare-const b Int) (declare-const n Int)
(push)
(assert (and (>= m 1) (>= n 1)))
(assert (or (< (+ a m) b) (< (+ b n) a)))   ; disjoint
(assert (not (or (>= (- b (+ a m)) 1) (>= (- a (+ b n)) 1))))
(check-sat)
(pop)
(push)
(declare-const x Real) (declare-const y Real) (declare-const z Real)
(declare-const lx Real) (declare-const hx Real) (declare-const ly Real) (declare-const hy Real)
(declare-const lz Real) (declare-const hz Real)
(declare-const mx Real) (declare-const nx Real) (declare-const my Real) (declare-const ny Real)
(declare-const mz Real) (declare-const nz Real)
; every axis' intervals [l, h] and [m, n] meet ...
(assert (and (<= lx nx) (<= mx hx) (<= ly ny) (<= my hy) (<= lz nz) (<= mz hz)))
(assert (and (<= lx hx) (<= mx nx) (<= ly hy) (<= my ny) (<= lz hz) (<= mz nz)))
; ... then the boxes share the point (max of lows), negated:
(define-fun px () Real (ite (>= lx mx) lx mx))
(define-fun py () Real (ite (>= ly my) ly my))
(define-fun pz () Real (ite (>= lz mz) lz mz))
(assert (not (and (<= lx px hx) (<= mx px nx) (<= ly py hy) (<= my py ny) (<= lz pz hz) (<= mz pz nz))))
(check-sat)
(pop)

; Proof obligation X-CARRY (proofs/octree-completeness.md, "Carried pairs"):
; the report of step t with carrying equals the report without it.
; Primitives are an uninterpreted sort. listed/listedp: listed at t / t-1;
; changed(a): its extended shape differs from t-1's (only a listed primitive
; changes); setup: a set-up change since t-1 (puts every listed primitive in
; C_t). test(a, b) at t and testp at t-1 are the conservative narrow phase
; with compatibility, a deterministic function of the two shapes: equal when
; neither shape changed and no set-up change happened.
; Code: `Index::Step` (src/core/index/index.cpp): C_t, the carry, the merge.
; Assumptions A-CARRY (tests: unit:carried pairs: an unchanged primitive keeps
; its pairs, and a set-up change is seen; unit:X1 X2: every strategy reports
; the same pairs as naive, Validate after every step, whose reference has
; carrying off) and X3 for the fresh part (the other obligations).
; Query, expected unsat: some pair is in R_t but not in fresh U carried, or
; the other way, or in both.
(set-logic UF)
(declare-sort P 0)
(declare-fun listed (P) Bool)
(declare-fun listedp (P) Bool)
(declare-fun changed (P) Bool)
(declare-const setup Bool)
(declare-fun test (P P) Bool)
(declare-fun testp (P P) Bool)
(assert (forall ((a P)) (=> (changed a) (listed a))))
(assert (forall ((a P) (b P)) (=> (and (not (changed a)) (not (changed b)) (not setup)) (= (test a b) (testp a b)))))
(define-fun C ((a P)) Bool (and (listed a) (or (changed a) (not (listedp a)) setup)))
(define-fun U ((a P)) Bool (and (listed a) (not (C a))))
(define-fun R ((a P) (b P)) Bool (and (or (listed a) (listed b)) (test a b)))
(define-fun Rp ((a P) (b P)) Bool (and (or (listedp a) (listedp b)) (testp a b)))
(define-fun fresh ((a P) (b P)) Bool (and (or (C a) (C b)) (test a b)))
(define-fun carried ((a P) (b P)) Bool (and (Rp a b) (not (C a)) (not (C b)) (or (U a) (U b))))
(declare-const x P)
(declare-const y P)
(assert (or (not (= (R x y) (or (fresh x y) (carried x y)))) (and (fresh x y) (carried x y))))
(check-sat)

; Negative control of carried_pairs: a primitive listed at t but not at t-1
; left out of C_t (its pairs then come from a report that did not hold them:
; one with an unlisted partner is lost). Expected sat.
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
(define-fun C ((a P)) Bool (and (listed a) (or (changed a) setup)))  ; the planted error: a newly listed primitive is not in C_t
(define-fun U ((a P)) Bool (and (listed a) (not (C a))))
(define-fun R ((a P) (b P)) Bool (and (or (listed a) (listed b)) (test a b)))
(define-fun Rp ((a P) (b P)) Bool (and (or (listedp a) (listedp b)) (testp a b)))
(define-fun fresh ((a P) (b P)) Bool (and (or (C a) (C b)) (test a b)))
(define-fun carried ((a P) (b P)) Bool (and (Rp a b) (not (C a)) (not (C b)) (or (U a) (U b))))
(declare-const x P)
(declare-const y P)
(assert (or (not (= (R x y) (or (fresh x y) (carried x y)))) (and (fresh x y) (carried x y))))
(check-sat)

; Negative control of budget_fallback: without H2 (movers do not test the
; primitives on the fallback list) a pair with a static primitive whose links
; are incomplete is missed. Expected sat.
(set-logic UF)
(declare-sort P 0)
(declare-sort L 0)
(declare-fun fb (P) Bool)
(declare-fun changed (P) Bool)
(declare-fun overlap (P P) Bool)
(declare-fun holds (L P) Bool)
(declare-fun cand (P P) Bool)
(assert (forall ((m P) (o P)) (=> (and (changed m) (fb m)) (cand m o))))                            ; H1
; H2 dropped: the planted error
(assert (forall ((a P) (b P)) (=> (and (not (fb a)) (not (fb b)) (overlap a b))
                                   (exists ((l L)) (and (holds l a) (holds l b))))))                 ; H3
(assert (forall ((m P) (o P) (l L)) (=> (and (changed m) (holds l m) (holds l o)) (cand m o))))      ; H4
(declare-const m P)
(declare-const o P)
(assert (and (changed m) (overlap m o) (not (cand m o))))
(check-sat)

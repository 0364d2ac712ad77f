; Proof obligation X7 (proofs/octree-completeness.md, "The budget fallback",
; step 4): under any node and membership budget, every imminent pair of a
; changed primitive is a candidate of the step.
; Primitives and leaves are uninterpreted sorts. fb(a): a is on the fallback;
; holds(l, a): leaf l holds a; overlap(a, b): the extended shapes may overlap;
; changed(m): m is updated in this step; cand(m, o): the pair is tested.
; Hypotheses, one per mechanism of the code (src/core/index/index.cpp):
;  H1 a changed primitive on the fallback is tested against every primitive;
;  H2 a changed primitive tests every primitive on the fallback list;
;  H3 exact links (X3, the theorem, and step 3: a primitive not on the
;     fallback keeps exact links): two primitives not on the fallback whose
;     shapes overlap share a leaf (a point of the overlap lies in a leaf, which
;     holds both);
;  H4 a changed primitive tests its leaf-mates.
; Assumption tests: unit:X7: under tight node and membership budgets every
; strategy still reports naive's pairs; unit:X7: on the membership fallback no
; exact pair is missed, and the index recovers.
; Query, expected unsat: an overlapping pair with a changed member is not a candidate.
(set-logic UF)
(declare-sort P 0)
(declare-sort L 0)
(declare-fun fb (P) Bool)
(declare-fun changed (P) Bool)
(declare-fun overlap (P P) Bool)
(declare-fun holds (L P) Bool)
(declare-fun cand (P P) Bool)
(assert (forall ((m P) (o P)) (=> (and (changed m) (fb m)) (cand m o))))                            ; H1
(assert (forall ((m P) (o P)) (=> (and (changed m) (fb o)) (cand m o))))                            ; H2
(assert (forall ((a P) (b P)) (=> (and (not (fb a)) (not (fb b)) (overlap a b))
                                   (exists ((l L)) (and (holds l a) (holds l b))))))                 ; H3
(assert (forall ((m P) (o P) (l L)) (=> (and (changed m) (holds l m) (holds l o)) (cand m o))))      ; H4
(declare-const m P)
(declare-const o P)
(assert (and (changed m) (overlap m o) (not (cand m o))))
(check-sat)

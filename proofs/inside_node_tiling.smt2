; prover: cvc5
; Proof obligation X3-INT (proofs/octree-completeness.md, the inside-node
; check generalized to several locations): when the old locations L_j of a
; primitive tile a box U exactly (their volumes, counted in minimum cells, add
; up to U's) and the new bounds lie strictly inside U, every leaf X the new
; shape meets is one of the L_j.
; Code: `Octree::Update` (src/core/index/octree.cpp): the volume sum in
; 128-bit minimum cells, u_lo/u_hi from the integer positions.
; Assumptions A-GRID (unit:A-GRID every leaf of the octree lies on the dyadic
; grid of the minimum edge) and A-LINKS (unit:location links name exactly the
; leaves that hold the primitive): the locations are distinct leaves, and
; leaves are dyadic cells that are never nested.
; Queries, each expected unsat (cvc5: finite sets with cardinality, bit-vectors):
;  (1) the count: the minimum cells of the L_j are pairwise disjoint subsets of
;      U's; adding one set disjoint from the union so far adds its cardinality
;      (the induction step over j), and a subset of U with |U| elements is U:
;      so the L_j cover U exactly;
;  (2) dyadic nesting, per axis, over 32-bit integer positions (the code's
;      form): cells [i 2^s, (i+1) 2^s) and [j 2^t, (j+1) 2^t) with s >= t whose
;      interiors meet are nested: j >> (s - t) = i. Two leaves are never
;      nested, so leaves whose interiors meet are the same leaf;
; Composition (written proof): X meets a point y interior to U; near y, X's
; interior lies in U, which the L_j cover (1); so X's interior meets some
; L_j's interior, and by (2) X = L_j.
(set-logic ALL)
(declare-const S (Set Int))
(declare-const A (Set Int))
(declare-const U (Set Int))
(push)
(assert (= (set.inter S A) (as set.empty (Set Int))))
(assert (not (= (set.card (set.union S A)) (+ (set.card S) (set.card A)))))
(check-sat)
(pop)
(push)
(assert (set.subset S U))
(assert (= (set.card S) (set.card U)))
(assert (not (= S U)))
(check-sat)
(pop)
(push)
(declare-const i (_ BitVec 32)) (declare-const j (_ BitVec 32))
(declare-const s (_ BitVec 32)) (declare-const t (_ BitVec 32))
(assert (bvule t s))
(assert (bvule s #x00000018))          ; at most 24 levels (the index's depth limit)
(assert (bvult i (bvlshr #x01000000 s)))  ; i 2^s < 2^24: inside the root
(assert (bvult j (bvlshr #x01000000 t)))
; interiors meet: j 2^t < (i+1) 2^s and i 2^s < (j+1) 2^t
(assert (bvult (bvshl j t) (bvshl (bvadd i #x00000001) s)))
(assert (bvult (bvshl i s) (bvshl (bvadd j #x00000001) t)))
(assert (not (= (bvlshr j (bvsub s t)) i)))
(check-sat)
(pop)

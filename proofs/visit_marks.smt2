; Proof obligation X3-VM (proofs/octree-completeness.md, "visit marks" and
; "Splits during the update"): a visit mark never hides a leaf the new shape
; meets that does not hold it at the end of the update.
; Nodes are an uninterpreted sort; the predicates describe the state after
; the loop over the old locations of `Octree::Update`
; (src/core/index/octree.cpp). A node is marked in this check only by
;  M1 being an old location (marked first; kept when still met, the entry is
;     deleted otherwise);
;  M2 UpdateNbr on a met leaf: marked, then AddAndRefine adds the primitive;
;     a split there hands it to the children it meets (the same cell test)
;     and marks them;
;  M3 a neighbour or child that is not met (a leaf or a split node);
;  M4 UpdateNbr on a met split node: marked on entry, then every one of its
;     eight children is tested: a met child entered (M2 or M4 again), an
;     unmet one marked (M3). So a marked split node the shape meets has
;     every child marked (the work bound's marking rule, proofs/work-bound.md:
;     no node is tested twice, and a second entry from another direction,
;     which the mark now skips, would find nothing new).
; Assumptions: A-NBR (unit:neighbour finding ...), unit:a primitive moving
; into each of the 26 neighbours is found there, and unit:X1 X2 ... (Validate
; after every step).
; Queries, each expected unsat:
;  (1) a marked leaf the new shape meets does not hold it;
;  (2) the induction step over a marked split node's subtree (written proof:
;      by depth, from the node down): a child that the shape meets is
;      marked, so (1) for a leaf child, and this step again for a split one.
(set-logic UF)
(push)
(declare-sort N 0)
(declare-fun marked (N) Bool)
(declare-fun old (N) Bool)
(declare-fun added (N) Bool)
(declare-fun meets (N) Bool)
(declare-fun holds (N) Bool)
(declare-fun leaf (N) Bool)
(assert (forall ((n N)) (=> (marked n) (or (old n) (added n) (and (leaf n) (not (meets n)))))))  ; M1 M2 M3
(assert (forall ((n N)) (=> (and (old n) (meets n)) (holds n))))      ; M1: still met, kept
(assert (forall ((n N)) (=> (and (added n) (meets n)) (holds n))))    ; M2: added (split: by the cell test)
(declare-const x N)
(assert (and (leaf x) (marked x) (meets x) (not (holds x))))
(check-sat)
(pop)
(push)
(declare-sort N 0)
(declare-fun marked (N) Bool)
(declare-fun meets (N) Bool)
(declare-fun leaf (N) Bool)
(declare-fun child (N N) Bool)
(assert (forall ((n N) (c N)) (=> (and (marked n) (not (leaf n)) (meets n) (child n c)) (marked c))))  ; M4
(declare-const n0 N)
(declare-const c0 N)
(assert (and (marked n0) (not (leaf n0)) (meets n0) (child n0 c0) (meets c0) (not (marked c0))))
(check-sat)
(pop)

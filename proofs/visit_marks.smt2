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
;  M3 a neighbour or child that is a leaf and is not met.
; Assumptions: A-NBR (unit:neighbour finding ...), unit:a primitive moving
; into each of the 26 neighbours is found there, and unit:X1 X2 ... (Validate
; after every step).
; Query, expected unsat: a marked leaf the new shape meets does not hold it.
(set-logic UF)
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

; prover: cvc5
; Proof obligation X8-MARK (proofs/work-bound.md, step 2): in one update
; every node is tested at most once, so the cell tests of the neighbour
; search are at most T, the nodes in use. The update tests a node only when
; it is unmarked, and marks it when it tests it (`Octree::Update`'s
; neighbour loop and `UpdateNbr`, src/core/index/octree.cpp: a met node is
; marked on entry, an unmet one at once, split or leaf). Induction over the
; tests (written proof): the tested set S grows by one unmarked node x per
; test, x in the nodes N, so the count equals |S| and |S| <= |N|.
; Assumption A-MARK (test: unit:X8 work bound: the paper's tasks, as recorded
; and with every link moving, which counts the tests against T): the marks
; of the update's own check number are exactly the nodes tested in it, and
; the old locations (marked at the start, tested only for "still met").
; Queries, each expected unsat (cvc5: finite sets with cardinality):
;  (1) the induction step: count = |S|, S subset of N, x in N and x not in S
;      (unmarked), then count + 1 = |S u {x}| and S u {x} is a subset of N;
;  (2) the conclusion: count = |S| and S subset of N give count <= |N|.
(set-logic ALL)
(declare-const S (Set Int))
(declare-const N (Set Int))
(declare-const x Int)
(declare-const count Int)
(push)
(assert (= count (set.card S)))
(assert (set.subset S N))
(assert (set.member x N))
(assert (not (set.member x S)))
(assert (not (and (= (+ count 1) (set.card (set.union S (set.singleton x))))
                  (set.subset (set.union S (set.singleton x)) N))))
(check-sat)
(pop)
(push)
(assert (= count (set.card S)))
(assert (set.subset S N))
(assert (not (<= count (set.card N))))
(check-sat)
(pop)

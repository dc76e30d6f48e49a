/*  Knowledge base of domains/blocksworld.rmdp (included with `kb include`).

    Provided by the compiler: the fluent on/2 (asserted per state), the type
    predicates block/1 and place/1 (table and every block are places), and the
    task parameters as param(Name, Block) facts.

    `table` is a prefix operator of SWI-Prolog (the tabling directive), so the
    constant is written `(table)` in clause bodies and heads: `X \== table`
    would be a syntax error.

    Every predicate below terminates on any set of on/2 facts, also on the
    illegal states (a block in two places, a cycle) that the integrity
    constraints must report: the derived predicates are computed before the
    constraints are checked.
*/

% clear(P): nothing is on place P; the table always has room.
clear((table)).
clear(B) :- block(B), \+ on(_, B).

% above(B, P): P is reached from block B by following on/2 one or more times.
% The visited list keeps it finite when on/2 has a cycle.
above(B, P) :- on(B, Q), chain(Q, P, [B]).

chain(Q, Q, _).
chain(Q, P, Seen) :-
    Q \== (table),
    \+ memberchk(Q, Seen),
    on(Q, R),
    chain(R, P, [Q|Seen]).

% The goal tower, bottom first, from the task parameters.
goal_order([Bottom, Lower, Upper, Top]) :-
    param(bottom, Bottom), param(lower, Lower), param(upper, Upper), param(top, Top).

% goal_tower: the current state is the goal tower.
goal_tower :- goal_order(Order), stacked(Order, (table)).

stacked([], _).
stacked([B|Bs], Below) :- on(B, Below), stacked(Bs, B).

% places_of(Block, Count): how many places Block is on.
places_of(B, N) :- block(B), findall(P, on(B, P), Ps), length(Ps, N).

/*  Legal configurations as lists Block-Place, for `initial uniform ... where`
    (no fluent is asserted when the initial distribution is built).  A
    configuration is legal when every block is on one other place, at most one
    block is on each block, and following on/2 from a block reaches the table.
*/
legal_configuration(Config) :-
    assign_places(Config),
    \+ ( member(B1-X, Config), member(B2-X, Config), B1 \== B2, X \== (table) ),
    forall(member(B-_, Config), grounded(Config, B, [])).

assign_places([]).
assign_places([B-P|Rest]) :- place(P), P \== B, assign_places(Rest).

grounded(_, (table), _) :- !.
grounded(Config, B, Seen) :-
    \+ memberchk(B, Seen),
    memberchk(B-P, Config),
    grounded(Config, P, [B|Seen]).

% The configuration list is the goal tower.
goal_configuration(Config) :- goal_order(Order), stacked_in(Order, (table), Config).

stacked_in([], _, _).
stacked_in([B|Bs], Below, Config) :- memberchk(B-Below, Config), stacked_in(Bs, B, Config).

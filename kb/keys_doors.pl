/*  Knowledge base of domains/keys_doors.rmdp (included with `kb include`).

    Provided by the compiler: the fluents at/1, has/1 and open/1 (asserted per
    state), the static facts adjacent/3, door_between/3, key_at/2, opens/2 and
    perpendicular/2 of domains/keys_doors.facts, the type predicates cell/1,
    direction/1, key/1, door/1, and the task parameter param(goal, Cell).
*/

% door_on(Door, C1, C2): Door separates the adjacent cells C1 and C2 (either way round).
door_on(Door, C1, C2) :- door_between(Door, C1, C2).
door_on(Door, C1, C2) :- door_between(Door, C2, C1).

% passable(C1, C2): no closed door between the adjacent cells C1 and C2.
passable(C1, C2) :- \+ ( door_on(Door, C1, C2), \+ open(Door) ).

% target(Direction, Cell): where a step in Direction from the agent's cell leads, if it can be taken.
target(Dir, To) :- at(From), adjacent(From, Dir, To), passable(From, To).

% Derived, part of the state description.
next_to_door(Door) :- at(C), door_on(Door, C, _).
key_here(Key) :- at(C), key_at(Key, C), \+ has(Key).
at_goal :- param(goal, G), at(G).

/*  move_outcome(Dir, Prob, Add, Del): the outcomes of move(Dir).  The agent goes
    in Dir with probability 0.8 and slips to each perpendicular direction with
    probability 0.1; a slip into a wall or a closed door leaves it in place.
    Slips that end in the same cell are summed here, so that every solution is
    a different outcome (the compiler collects the solutions as a set: two
    identical solutions would count once).
*/
move_outcome(Dir, Prob, Add, Del) :-
    at(From),
    findall(P-To, landing(Dir, From, P, To), Landings),
    findall(To, member(_-To, Landings), Cells0),
    sort(Cells0, Cells),
    member(To, Cells),
    findall(P, member(P-To, Landings), Ps),
    sum_list(Ps, Prob),
    (   To == From
    ->  Add = [], Del = []
    ;   Add = [at(To)], Del = [at(From)]
    ).

% landing(Dir, From, P, To): with probability P the move lands on To (From when blocked).
landing(Dir, From, P, To) :-
    (   P = 0.8, Actual = Dir
    ;   P = 0.1, perpendicular(Dir, Actual)
    ),
    (   target(Actual, To0) -> To = To0 ; To = From ).

/*  Knowledge base of domains/navigation.rmdp (included with `kb include`): the robot-navigation
    domain of Section 5.1 of the paper.  docs/navigation.md explains every definition and why.

    Provided by the compiler: the fluent at/1 (asserted per state), the type predicates cell/1,
    room/1, corridor/1, door/1, marker/1, object/1, percent/1, metric/1, tie_rule/1, cost/1, and
    the task parameters param(goal, Cell), param(slip, Percent), param(distance, Metric),
    param(ties, TieRule) and param(step_cost, Cost).  Provided by domains/navigation.map (a `kb
    include` before this file): map_rows/1, the ASCII map as a list of strings.

    Everything that depends only on the map and the task (cell numbering, regions, doors,
    markers, the distances to the goal, the cells within sight) is computed ONCE, by the goal
    directives at the end of this file, and asserted as facts.  A state's query then only looks
    facts up, so compiling a task costs milliseconds, not a BFS per state.
*/

:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(pairs)).
:- use_module(library(aggregate)).
:- use_module(library(ordsets)).
:- use_module(library(solution_sequences)).

:- dynamic square/4, adjacent/2, region_of/2, door_cells/3, marker_cell/2, goal_distance/2,
           cell_key/2, region_key/2, sight/3.

% ------------------------------------------------------------------------------------- the map

%  map_char(X, Y, Char): column X and row Y (both from 0, row 0 at the top) of the map hold Char.
map_char(X, Y, Char) :-
    map_rows(Rows),
    nth0(Y, Rows, Row),
    string_chars(Row, Chars),
    nth0(X, Chars, Char).

%  free_char(Char): Char marks a free cell (every character but the wall '#').
free_char(Char) :- Char \== '#'.

%  free_squares(Squares): the free squares X-Y-Char in row-major order (top row first, left to
%  right): the N-th element is cell N.  This order is the documented cell numbering.
free_squares(Squares) :-
    findall(X-Y-Char, ( map_char(X, Y, Char), free_char(Char) ), Unsorted),
    map_list_to_pairs(row_major_key, Unsorted, Keyed),
    keysort(Keyed, Sorted),
    pairs_values(Sorted, Squares).

row_major_key(X-Y-_, Y-X).

%  numbered_squares(List): N-X-Y-Char for each free square, N = 1, 2, ...
numbered_squares(List) :-
    free_squares(Squares),
    length(Squares, Count),
    numlist(1, Count, Numbers),
    maplist(number_square, Numbers, Squares, List).

number_square(N, X-Y-Char, N-X-Y-Char).

%  The characters of the map (docs/navigation.md): 'A'..'Z' room cells (room r1 is 'A', r2 'B',
%  ...), 'a'..'z' corridor cells (corridor c1 is 'a', ...), '+' a door (a cell of the room it
%  opens, between that room and one corridor), '1'..'9' a fiducial marker standing in corridor
%  c1..c9 (the digit names the corridor, so that a marker may stand where two corridors meet).
room_char(Char) :- char_code(Char, Code), Code >= 0'A, Code =< 0'Z.
corridor_char(Char) :- char_code(Char, Code), Code >= 0'a, Code =< 0'z.

%  letter_region(Char, Region): the room or corridor constant named by a region letter.
letter_region(Char, Region) :-
    room_char(Char), !,
    char_code(Char, Code), I is Code - 0'A + 1,
    atom_concat(r, I, Region).
letter_region(Char, Region) :-
    corridor_char(Char),
    char_code(Char, Code), I is Code - 0'a + 1,
    atom_concat(c, I, Region).

marker_char(Char) :- char_code(Char, Code), Code >= 0'1, Code =< 0'9.

%  marker_region(Char, Corridor): the corridor a marker digit names.
marker_region(Char, Corridor) :- marker_char(Char), atom_number(Char, I), atom_concat(c, I, Corridor).

%  square_neighbour(N, M): cells N and M are side by side (4-neighbourhood) on the map.
square_neighbour(N, M) :-
    square(N, X, Y, _),
    (   X1 is X + 1, Y1 = Y ; X1 is X - 1, Y1 = Y ; X1 = X, Y1 is Y + 1 ; X1 = X, Y1 is Y - 1 ),
    square(M, X1, Y1, _).

%  letter_neighbour_region(N, Kind, Region): a neighbour of N is a plain room (Kind = room) or
%  corridor (Kind = corridor) cell of Region.
letter_neighbour_region(N, room, Region) :-
    square_neighbour(N, M), square(M, _, _, Char), room_char(Char), letter_region(Char, Region).
letter_neighbour_region(N, corridor, Region) :-
    square_neighbour(N, M), square(M, _, _, Char), corridor_char(Char), letter_region(Char, Region).

%  The region of each cell: its letter, the corridor its marker digit names, or for a door the
%  one room next to it.  check_map/0 rejects doors whose room is ambiguous.
cell_region(N, Region) :-
    square(N, _, _, Char),
    (   letter_region(Char, Region0) -> Region = Region0
    ;   marker_region(Char, Region0) -> Region = Region0
    ;   Char == '+' -> setof(R, letter_neighbour_region(N, room, R), [Region])
    ).

%  The corridor cell a door opens onto: its one neighbour that is a corridor or marker cell.
door_corridor_cell(N, CorridorCell) :-
    setof(M, ( square_neighbour(N, M), square(M, _, _, Char), ( corridor_char(Char) ; marker_char(Char) ) ),
          [CorridorCell]).

%  numbered_objects(Kind, Prefix, List): Id-Cell for the doors (Kind door, ids d1, d2, ...) or
%  markers (Kind marker, m1, m2, ...), numbered in the order of their cells.
object_square(door, N) :- square(N, _, _, '+').
object_square(marker, N) :- square(N, _, _, Char), marker_char(Char).

numbered_objects(Kind, Prefix, List) :-
    findall(N, object_square(Kind, N), Cells),
    length(Cells, Count),
    numlist(1, Count, Numbers),
    maplist(numbered_object(Prefix), Numbers, Cells, List).

numbered_object(Prefix, I, N, Id-N) :- atom_concat(Prefix, I, Id).

% ------------------------------------------------------------------------------- map checks

%  map_error(Message): something in the map contradicts the domain's declarations or the rules
%  of docs/navigation.md.  check_map/0 throws the first one found, so that the KB is rejected
%  with a message that names the problem.
map_error(Message) :-
    square(N, _, _, Char),
    \+ ( letter_region(Char, _) ; Char == '+' ; marker_char(Char) ),
    format(atom(Message), "cell ~w holds '~w', which is not a region letter, '+', a marker digit or '#'", [N, Char]).
map_error(Message) :-
    square(N, _, _, '+'),
    \+ ( setof(R, letter_neighbour_region(N, room, R), [_]), door_corridor_cell(N, _) ),
    format(atom(Message), "door cell ~w must touch the cells of exactly one room and one corridor cell", [N]).
map_error(Message) :-
    square(N, _, _, Char), marker_region(Char, C),
    \+ ( square(M, _, _, L), corridor_char(L), letter_region(L, C), adjacent(N, M) ),
    format(atom(Message), "marker cell ~w names corridor ~w but touches no cell of it", [N, C]).
map_error(Message) :-
    findall(N, square(N, _, _, _), Cells), length(Cells, Count),
    aggregate_all(count, cell(_), Declared),
    Count =\= Declared,
    format(atom(Message), "the map has ~w free cells but the domain declares ~w cells", [Count, Declared]).
map_error(Message) :-
    member(Type, [room, corridor, door, marker]),
    map_constants(Type, Found),
    findall(C, declared_constant(Type, C), Declared0), msort(Declared0, Declared),
    Found \== Declared,
    format(atom(Message), "the map defines the ~ws ~w but the domain declares ~w", [Type, Found, Declared]).
map_error(Message) :-
    \+ ( param(goal, G), region_of(G, R), room(R), \+ square(G, _, _, '+') ),
    param(goal, G),
    format(atom(Message), "the goal cell ~w is not a room cell (doors excluded)", [G]).
map_error(Message) :-
    square(N, _, _, _), \+ goal_distance(N, _),
    format(atom(Message), "cell ~w cannot reach the goal on the map", [N]).

declared_constant(room, C) :- room(C).
declared_constant(corridor, C) :- corridor(C).
declared_constant(door, C) :- door(C).
declared_constant(marker, C) :- marker(C).

%  map_constants(Type, Sorted): the constants of Type that the map defines.
map_constants(room, Rooms) :- setof(R, N^( region_of(N, R), room_letter_cell(N) ), Rooms).
map_constants(corridor, Corridors) :- setof(C, N^( region_of(N, C), corridor_letter_cell(N) ), Corridors).
map_constants(door, Doors) :- findall(D, door_cells(D, _, _), Doors0), msort(Doors0, Doors).
map_constants(marker, Markers) :- findall(M, marker_cell(M, _), Markers0), msort(Markers0, Markers).

room_letter_cell(N) :- square(N, _, _, Char), room_char(Char).
corridor_letter_cell(N) :- square(N, _, _, Char), corridor_char(Char).

check_map :-
    (   map_error(Message) -> throw(error(domain_error(navigation_map, Message), _)) ; true ).

% -------------------------------------------------------------------------------- distances

%  bfs_distances(Sources, Pairs): Cell-Distance for every cell reachable from the cells Sources
%  (distance 0) over side-by-side free cells: a breadth-first search, layer by layer.
bfs_distances(Sources, Pairs) :-
    sort(Sources, Start),
    findall(S-0, member(S, Start), Pairs0),
    bfs_layers(Start, Start, 0, Pairs0, Pairs).

bfs_layers([], _, _, Pairs, Pairs) :- !.
bfs_layers(Frontier, Visited, D, Acc, Pairs) :-
    D1 is D + 1,
    findall(M, ( member(N, Frontier), adjacent(N, M), \+ ord_memberchk(M, Visited) ), Next0),
    sort(Next0, Next),
    ord_union(Visited, Next, Visited1),
    findall(M-D1, member(M, Next), Layer),
    append(Acc, Layer, Acc1),
    bfs_layers(Next, Visited1, D1, Acc1, Pairs).

%  within_two(N, Pairs): M-K for every cell M at most two steps from N (K = 0, 1, 2): the cells
%  the robot sees from N (vision range two cells; walls block it, doors do not).
within_two(N, Pairs) :-
    findall(M-1, adjacent(N, M), One),
    findall(M, ( member(A-1, One), adjacent(A, M), M \== N, \+ adjacent(N, M) ), Two0),
    sort(Two0, Two),
    findall(M-2, member(M, Two), TwoPairs),
    append([[N-0], One, TwoPairs], Pairs).

% ------------------------------------------------------------------- facts built at load time

%  square(Cell, X, Y, Char), adjacent(Cell, Cell), region_of(Cell, Region),
%  door_cells(Door, DoorCell, CorridorCell), marker_cell(Marker, Cell).
:- numbered_squares(List), forall(member(N-X-Y-Char, List), assertz(square(N, X, Y, Char))).
:- forall(square_neighbour(N, M), assertz(adjacent(N, M))).
:- forall(( square(N, _, _, _), cell_region(N, R) ), assertz(region_of(N, R))).
:- numbered_objects(door, d, Doors),
   forall(( member(D-N, Doors), door_corridor_cell(N, C) ), assertz(door_cells(D, N, C))).
:- numbered_objects(marker, m, Markers), forall(member(M-N, Markers), assertz(marker_cell(M, N))).

%  goal_distance(Cell, D): the length of a shortest path from Cell to the goal cell.
:- param(goal, G), bfs_distances([G], Pairs), forall(member(N-D, Pairs), assertz(goal_distance(N, D))).

%  The task's reading of "closer to the goal" (param distance, docs/navigation.md): every point
%  the robot compares (a cell, the doorway between a door cell and its corridor cell) gets an
%  integer KEY whose order is the order of its distance to the goal, so that comparisons are exact:
%    path:      2 * the length of a shortest path over free cells (a doorway: 2 * the nearer of
%               its two cells + 1, half-way between them);
%    manhattan: |dx| + |dy| to the goal cell, walls ignored, in half cells (2 * |dx| + 2 * |dy|;
%               a doorway is the mid-point of its two cells);
%    euclidean: the straight line to the goal cell, walls ignored: the squared length in half
%               cells ((2 dx)^2 + (2 dy)^2; the square root keeps the order).
task_metric(Metric) :- param(distance, Metric).

%  point_key(Metric, X2, Y2, Key): the key of the point at doubled coordinates X2, Y2 (a cell
%  X, Y is 2X, 2Y; a doorway between two cells is at the sum of their coordinates).
point_key(manhattan, X2, Y2, Key) :-
    param(goal, G), square(G, GX, GY, _),
    Key is abs(X2 - 2 * GX) + abs(Y2 - 2 * GY).
point_key(euclidean, X2, Y2, Key) :-
    param(goal, G), square(G, GX, GY, _),
    Key is (X2 - 2 * GX) ^ 2 + (Y2 - 2 * GY) ^ 2.

%  cell_key(Cell, Key) for the task's metric.
:- task_metric(path) -> forall(goal_distance(N, D), ( K is 2 * D, assertz(cell_key(N, K)) ))
   ; task_metric(M), forall(square(N, X, Y, _), ( X2 is 2 * X, Y2 is 2 * Y, point_key(M, X2, Y2, K),
                                              assertz(cell_key(N, K)) )).

%  region_key(Region, Key): the key of the region's nearest cell to the goal.
:- forall(( region_of(_, R), \+ region_key(R, _) ),
          ( aggregate_all(min(K), ( region_of(N, R), cell_key(N, K) ), Min),
            assertz(region_key(R, Min)) )).

%  sight(Cell, Seen, K): Seen is K <= 2 steps from Cell.
:- forall(square(N, _, _, _), ( within_two(N, Pairs), forall(member(M-K, Pairs), assertz(sight(N, M, K))) )).

:- check_map.

% -------------------------------------------------------------------- distances of objects

%  object_key(Object, Key): the key of Object's distance to the goal:
%    door:     the doorway between the door cell and its corridor cell (with the path metric
%              half-way between the two, so never equal to the agent's);
%    marker:   its cell;
%    room, corridor: its nearest cell to the goal.
object_key(Door, Key) :-
    door_cells(Door, N, C), !,
    doorway_key(N, C, Key).
object_key(Marker, Key) :-
    marker_cell(Marker, N), !,
    cell_key(N, Key).
object_key(Region, Key) :-
    region_key(Region, Key).

doorway_key(N, C, Key) :-
    task_metric(path), !,
    cell_key(N, KN), cell_key(C, KC),
    Key is min(KN, KC) + 1.
doorway_key(N, C, Key) :-
    task_metric(M), square(N, XN, YN, _), square(C, XC, YC, _),
    X2 is XN + XC, Y2 is YN + YC,
    point_key(M, X2, Y2, Key).

%  agent_key(Key): the key of the agent's cell.
agent_key(Key) :- at(C), cell_key(C, Key).

%  relative_side(ObjectKey, AgentKey, Side): the object is nearer to the goal than the agent
%  (app) or farther (away); an object as near as the agent is neither, or counts as the task's
%  param ties says (away or app).
relative_side(K, A, app) :- K < A, !.
relative_side(K, A, away) :- K > A, !.
relative_side(_, _, Side) :- param(ties, Side), Side \== neither.

% ------------------------------------------------------------------ the state predicates

agent_region(R) :- at(C), region_of(C, R).

inRoom(R) :- agent_region(R), room(R).
inCorridor(C) :- agent_region(C), corridor(C).

%  seeDoor(D): the door cell is within sight (the agent's own cell included).
seeDoor(D) :- at(C), door_cells(D, N, _), sight(C, N, _).

%  next_to_door(D): the agent stands on the door cell or side by side with it.
next_to_door(D) :- at(C), door_cells(D, N, _), sight(C, N, K), K =< 1.

%  Adjacent regions are seen only next to a door: from inside the room its corridor, from the
%  corridor its room.
seeAdjCorridor(Co) :- inRoom(R), next_to_door(D), door_cells(D, N, CC), region_of(N, R), region_of(CC, Co).
seeAdjRoom(R) :- inCorridor(_), next_to_door(D), door_cells(D, N, _), region_of(N, R).

%  Markers are seen only outside rooms: on the marker cell (next), one step away (near) or two
%  (far).
seeMarkerNext(M) :- marker_in_sight(M, 0).
seeMarkerNear(M) :- marker_in_sight(M, 1).
seeMarkerFar(M) :- marker_in_sight(M, 2).
marker_in_sight(M, K) :- inCorridor(_), at(C), marker_cell(M, N), sight(C, N, K).

%  seeEmptySpace: inside a room, nothing but empty floor in sight: no door and no adjacent
%  region.  (This is why the paper's sigma_2, a room cell that sees a door, has no
%  seeEmptySpace.)
seeEmptySpace :- inRoom(_), \+ seeDoor(_).

%  nearGoal: Manhattan distance at most 5 from the goal cell (walls ignored, as "Manhattan" says).
nearGoal :-
    at(C), param(goal, G),
    square(C, X, Y, _), square(G, GX, GY, _),
    abs(X - GX) + abs(Y - GY) =< 5.

%  seen_object(O): the objects appGoal/awayGoal relate: doors, adjacent rooms and corridors,
%  markers.  The agent's own room or corridor is not "seen".
seen_object(O) :- seeDoor(O).
seen_object(O) :- seeAdjRoom(O).
seen_object(O) :- seeAdjCorridor(O).
seen_object(O) :- marker_in_sight(O, _).

appGoal(O) :- object_side(O, app).
awayGoal(O) :- object_side(O, away).

object_side(O, Side) :-
    distinct(O, seen_object(O)), object_key(O, K), agent_key(A), relative_side(K, A, Side).

% ----------------------------------------------------------------------------- the motion

%  closer(Side, D, D0): a distance D is nearer to the goal than D0 (Side = app) or farther
%  (Side = away).
closer(app, D, D0) :- D < D0.
closer(away, D, D0) :- D > D0.

%  object_targets(Object, Cells): the cells the robot heads for when it goes to Object: a door
%  or marker cell; for an adjacent room the door cell it stands next to; for an adjacent
%  corridor the corridor cell of the door it stands next to.
object_targets(O, [N]) :- door_cells(O, N, _), !.
object_targets(O, [N]) :- marker_cell(O, N), !.
object_targets(O, Cells) :- room(O), !, findall(N, ( next_to_door(D), door_cells(D, N, _), region_of(N, O) ), Cells).
object_targets(O, Cells) :- corridor(O), findall(CC, ( next_to_door(D), door_cells(D, _, CC), region_of(CC, O) ), Cells).

%  step_towards(Object, Next): Next is a neighbour of the agent's cell one step nearer to the
%  nearest target of Object (a step along a shortest path; the targets are within sight, so
%  sight/3 holds every distance needed).
step_towards(O, Next) :-
    at(C),
    object_targets(O, Targets),
    aggregate_all(min(K), ( member(T, Targets), sight(C, T, K) ), K0),
    K0 > 0,
    K1 is K0 - 1,
    distinct(Next, ( adjacent(C, Next), member(T, Targets), sight(Next, T, K1) )).

%  go_object(Side, Kind, O): the precondition of goTo<Kind><Side>Goal(O): O is seen, of Kind,
%  app (or away) relative to the goal, and a step towards it exists.
go_object(Side, Kind, O) :-
    object_of_kind(Kind, O),
    (   Side == app -> appGoal(O) ; awayGoal(O) ),
    once(step_towards(O, _)).

object_of_kind(door, O) :- seeDoor(O).
object_of_kind(room, O) :- seeAdjRoom(O).
object_of_kind(corridor, O) :- seeAdjCorridor(O).
object_of_kind(marker, O) :- marker_in_sight(O, _).

%  empty_step(Side, Next): inside a room, Next is a neighbouring cell of the same room that is
%  not a door and is nearer to (app) or farther from (away) the goal by the task's metric (a step
%  always changes the distance: ties cannot occur).
empty_step(Side, Next) :-
    at(C), region_of(C, R), room(R), cell_key(C, K0),
    adjacent(C, Next), region_of(Next, R), \+ door_cells(_, Next, _),
    cell_key(Next, K), closer(Side, K, K0).

%  slip_probability(P): the task's slip probability (param slip = pN is N percent).
slip_probability(P) :- param(slip, S), atom_concat(p, Digits, S), atom_number(Digits, N), P is N / 100.

%  move_outcome(Targets, Prob, Add, Del): the robot moves to one of the cells Targets, uniformly,
%  or with the slip probability stays where it is.  Identical outcomes never occur (the targets
%  are distinct neighbours and none is the current cell).
move_outcome(Targets, Prob, Add, Del) :-
    at(C), slip_probability(Slip), length(Targets, K),
    (   member(T, Targets), Prob is (1 - Slip) / K, Add = [at(T)], Del = [at(C)]
    ;   Slip > 0, Prob = Slip, Add = [], Del = []
    ).

object_outcome(O, Prob, Add, Del) :-
    findall(N, step_towards(O, N), Targets),
    move_outcome(Targets, Prob, Add, Del).

empty_outcome(Side, Prob, Add, Del) :-
    findall(N, empty_step(Side, N), Targets0), sort(Targets0, Targets),
    move_outcome(Targets, Prob, Add, Del).

at_goal :- param(goal, G), at(G).

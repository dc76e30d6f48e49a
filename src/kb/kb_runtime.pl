/*  rmdp::kb Prolog runtime.

    Loaded once by the C++ engine (engine.cpp embeds this file as a string
    and loads it with load_files/2 + stream(S)).  It is trusted code: it is
    NOT subject to the sandbox.  Everything the C++ side calls lives here so
    that C++ only builds argument terms and converts results.

    Result protocol (never throws to C++ except for internal bugs):
      consult_sources/5 -> ok(Warnings) | error(Diags)
      query calls        -> ok(...) | false | error(Kind, Msg, File, Line, Col)
    Diag = diag(Severity, Kind, File, Line, Col, Message)   (Message: string)
*/

:- module(rmdp_kb_rt,
          [ rt_init/1,                  % +StackLimitBytes
            rt_skip_sandbox/0,          % tests only: no sandbox check
            consult_sources/5,          % +Module, +Sources, +TL, +SL, -Result
            declare_dynamic/3,          % +Module, +PIs, -Result
            unload_kb/1,                % +Module
            run_text_query/6,           % +M, +Text, +Max, +TL, +SL, -Result
            prepare_query/4,            % +M, +Text, +ParamNames, -Result
            run_goal/8,                 % +M, +Text, +Goal, +Template, +Max, +TL, +SL, -Result
            prepare_state/4,            % +M, +FluentPIs, +DerivedPIs, -Result
            eval_state/7                % +M, +Facts, +FluentHeads, +Goals, +TL, +SL, -Result
          ]).
:- use_module(library(sandbox), [safe_goal/1]).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(solution_sequences), [limit/2]).

:- dynamic
    kb_module/1,                        % M: created by us
    clause_loc/4,                       % ClauseRef, M, File, Line
    pred_loc/4.                         % M, Name/Arity, File, Line (first clause/decl)

%   Tests only (EngineOptions::check_sandbox = false): every goal passes the
%   sandbox check, to show what the operating-system confinement holds alone.
:- dynamic sandbox_skipped/0.
rt_skip_sandbox :-
    assertz(sandbox_skipped).

rt_init(StackLimit) :-
    set_prolog_flag(stack_limit, StackLimit),
    set_prolog_flag(debug_on_error, false),
    set_prolog_flag(report_error, false),
    nb_setval(rmdp_kb_exc, none).

                 /*******************************
                 *            MODULES           *
                 *******************************/

ensure_kb_module(M) :-
    (   kb_module(M)
    ->  true
    ;   current_module(M)
    ->  throw(kb_error(usage,
                       "module ~q exists and was not created by the knowledge-base engine"-[M]))
    ;   % base(system): the KB does not see (or inherit from) module user
        set_module(M:base(system)),
        assertz(kb_module(M))
    ).

%   Predicates defined in M itself (not imported, not system).
local_pi(M, N/A) :-
    current_predicate(M:N/A),
    functor(H, N, A),
    predicate_property(M:H, implementation_module(M)),
    \+ predicate_property(M:H, imported_from(_)).

unload_kb(M) :-
    (   kb_module(M)
    ->  forall(local_pi(M, PI), abolish(M:PI)),
        retractall(clause_loc(_, M, _, _)),
        retractall(pred_loc(M, _, _, _))
    ;   true
    ).

                 /*******************************
                 *           CONSULT            *
                 *******************************/

%!  consult_sources(+M, +Sources, +TL, +SL, -Result)
%
%   TL/SL: time (s) and stack (bytes) limits for goal directives.
%   Sources is a list src(Text, File, FirstLine). All sources are read
%   first (executing only declarations: op/3, dynamic/1, ...), then the
%   clause bodies and goal directives are sandbox-checked, and only if
%   everything is fine the clauses are added. On any error the module is
%   rolled back to its previous set of predicates.

consult_sources(M, Sources, TL, SL, Result) :-
    catch(consult_sources_(M, Sources, TL-SL, Result), E,
          ( internal_diag(E, D), Result = error([D]) )).

consult_sources_(M, Sources, Limits, Result) :-
    ensure_kb_module(M),
    findall(PI, local_pi(M, PI), Before),
    read_sources(Sources, M, Items, Diags0),
    partition(is_error, Diags0, Errors0, Warnings),
    (   memberchk(diag(error, syntax, _, _, _, _), Errors0)
    ->  Errors = Errors0, Refs = []          % checks would report noise
    ;   load_items(M, Items, Before, Limits, Errors0, Errors, Refs)
    ),
    (   Errors == []
    ->  Result = ok(Warnings)
    ;   rollback(M, Before, Refs),
        append(Errors, Warnings, All),
        Result = error(All)
    ).

is_error(diag(error, _, _, _, _, _)).

internal_diag(kb_error(Kind, Fmt-Args), diag(error, Kind, "", 0, 0, Msg)) :- !,
    format(string(Msg), Fmt, Args).
internal_diag(E, diag(error, load, "", 0, 0, Msg)) :-
    message_string(E, Msg).

rollback(M, Before, Refs) :-
    forall(member(R, Refs), ( catch(erase(R), _, true), retractall(clause_loc(R, _, _, _)) )),
    forall(( local_pi(M, PI), \+ memberchk(PI, Before) ),
           ( abolish(M:PI), retractall(pred_loc(M, PI, _, _)) )).

%   ---------------- reading ----------------

read_sources([], _, [], []).
read_sources([src(Text, File, First)|Ss], M, Items, Diags) :-
    Off is First - 1,
    setup_call_cleanup(open_string(Text, S),
                       read_terms(S, M, File, Off, 0, Items, Items1, Diags, Diags1),
                       close(S)),
    read_sources(Ss, M, Items1, Diags1).

read_terms(S, M, File, Off, NErr, Items, ItemsT, Diags, DiagsT) :-
    catch(read_term(S, T, [ module(M), term_position(P), singletons(Ss),
                            syntax_errors(error) ]),
          E, true),
    (   nonvar(E)
    ->  read_error_diag(E, S, File, Off, D),
        Diags = [D|Diags1],
        NErr1 is NErr + 1,
        (   NErr1 >= 20
        ->  Items = ItemsT,
            Diags1 = [diag(error, syntax, File, 0, 0, "too many syntax errors, giving up")|DiagsT]
        ;   read_terms(S, M, File, Off, NErr1, Items, ItemsT, Diags1, DiagsT)
        )
    ;   T == end_of_file
    ->  Items = ItemsT, Diags = DiagsT
    ;   stream_position_data(line_count, P, L0),
        Line is L0 + Off,
        rmdp_too_deep(T, Max)               % checked before anything recurses on T
    ->  format(string(Msg), "term is nested more than ~D levels deep \c
                             (the limit for knowledge-base text)", [Max]),
        Diags = [diag(error, syntax, File, Line, 0, Msg)|Diags1],
        read_terms(S, M, File, Off, NErr, Items, ItemsT, Diags1, DiagsT)
    ;   stream_position_data(line_count, P, L0),
        Line is L0 + Off,
        singleton_warnings(T, Ss, File, Line, Diags, Diags1),
        catch(handle_term(T, M, File, Line, Items, Items1, Diags1, Diags2), E2,
              ( message_string(E2, Msg),
                Items1 = Items, Diags1 = [diag(error, load, File, Line, 0, Msg)|Diags2] )),
        read_terms(S, M, File, Off, NErr, Items1, ItemsT, Diags2, DiagsT)
    ).

read_error_diag(error(syntax_error(What), stream(_, L, LP, _)), _, File, Off,
                diag(error, syntax, File, Line, Col, Msg)) :- !,
    Line is L + Off, Col is LP + 1,
    message_string(error(syntax_error(What), _), Msg).
read_error_diag(E, S, File, Off, diag(error, syntax, File, Line, 0, Msg)) :-
    line_count(S, L), Line is L + Off,
    message_string(E, Msg).

singleton_warnings((:- _), _, _, _, D, D) :- !.
singleton_warnings(_, Ss, File, Line, Diags, DiagsT) :-
    findall(N, ( member(N=_, Ss), \+ sub_atom(N, 0, _, _, '_') ), Names),
    (   Names == []
    ->  Diags = DiagsT
    ;   atomic_list_concat(Names, ', ', NL),
        format(string(Msg), "singleton variables: ~w", [NL]),
        Diags = [diag(warning, singleton, File, Line, 0, Msg)|DiagsT]
    ).

%   handle_term(+Term, +M, +File, +Line, -Items, ?ItemsT, -Diags, ?DiagsT)

handle_term((:- D), M, File, Line, Items, ItemsT, Diags, DiagsT) :- !,
    directive(D, M, File, Line, Items, ItemsT, Diags, DiagsT).
handle_term((?- D), M, File, Line, Items, ItemsT, Diags, DiagsT) :- !,
    directive(D, M, File, Line, Items, ItemsT, Diags, DiagsT).
handle_term((H --> B), _M, File, Line, Items, ItemsT, Diags, DiagsT) :- !,
    dcg_translate_rule((H --> B), Clause),
    clause_item(Clause, File, Line, Items, ItemsT, Diags, DiagsT).
handle_term(Clause, _M, File, Line, Items, ItemsT, Diags, DiagsT) :-
    clause_item(Clause, File, Line, Items, ItemsT, Diags, DiagsT).

clause_item(Clause, File, Line, Items, ItemsT, Diags, DiagsT) :-
    (   Clause = (H :- B) -> true ; H = Clause, B = true ),
    (   head_problem(H, Problem)
    ->  Items = ItemsT,
        Diags = [diag(error, load, File, Line, 0, Problem)|DiagsT]
    ;   Items = [clause(H, B, File, Line)|ItemsT],
        Diags = DiagsT
    ).

head_problem(H, "clause head is a variable") :- var(H), !.
head_problem(_:_, "module-qualified clause heads are not allowed in a knowledge base") :- !.
head_problem(H, Msg) :-
    \+ callable(H), !,
    format(string(Msg), "clause head ~q is not callable", [H]).
head_problem(H, Msg) :-
    control(H), !,
    functor(H, N, A),
    format(string(Msg), "cannot define control construct ~q", [N/A]).

control((_,_)).  control((_;_)).  control((_->_)).  control((_*->_)).
control(\+(_)).  control(!).      control(_:_).     control((_:-_)).

%   ---------------- directives ----------------

directive(D, _, File, Line, Items, Items, [diag(error, load, File, Line, 0, "directive is a variable")|T], T) :-
    var(D), !.
directive(D, M, File, Line, Items, ItemsT, Diags, DiagsT) :-
    (   declaration(D, M, File, Line, Items, ItemsT)
    ->  Diags = DiagsT
    ;   forbidden_directive(D)
    ->  Items = ItemsT,
        format(string(Msg), "directive ~q is not allowed in a knowledge base", [D]),
        Diags = [diag(error, sandbox, File, Line, 0, Msg)|DiagsT]
    ;   goal_directive(D, G)
    ->  Items = [goal(G, File, Line)|ItemsT],
        Diags = DiagsT
    ).

%   Declarations are executed while reading (they affect later clauses).
declaration(dynamic(Spec), M, File, Line, [dynamic(PIs, File, Line)|T], T) :-
    pi_list(Spec, M, PIs),
    forall(member(PI, PIs), ( dynamic(M:PI), note_pred_loc(M, PI, File, Line) )).
declaration(discontiguous(Spec), M, _, _, T, T) :-
    pi_list(Spec, M, _).
declaration(op(P, Type, Names), M, _, _, T, T) :-
    integer(P), P >= 0, P =< 1200, atom(Type),
    (   atom(Names) -> L = [Names] ; is_list(Names), maplist(atom, Names), L = Names ),
    forall(member(N, L), op(P, Type, M:N)).      % qualified: local to M
declaration(use_module(library(Lib)), M, _, _, T, T) :-
    allowed_library(Lib), M:use_module(library(Lib)).
declaration(use_module(library(Lib), Imports), M, _, _, T, T) :-
    allowed_library(Lib), is_list(Imports), M:use_module(library(Lib), Imports).
declaration(ensure_loaded(library(Lib)), M, _, _, T, T) :-
    allowed_library(Lib), M:use_module(library(Lib)).

allowed_library(Lib) :-
    atom(Lib),
    memberchk(Lib, [lists, apply, aggregate, pairs, ordsets, assoc, yall,
                    solution_sequences, occurs, ugraphs, rbtrees]).

forbidden_directive(D) :-
    callable(D),
    functor(D, N, A),
    forbidden_directive(N, A).

forbidden_directive(module, 2).          forbidden_directive(module, 3).
forbidden_directive(use_module, 1).      forbidden_directive(use_module, 2).
forbidden_directive(ensure_loaded, 1).   forbidden_directive(consult, 1).
forbidden_directive(include, 1).         forbidden_directive(load_files, 2).
forbidden_directive(table, 1).           forbidden_directive(multifile, 1).
forbidden_directive(meta_predicate, 1).  forbidden_directive(module_transparent, 1).
forbidden_directive(public, 1).          forbidden_directive(thread_local, 1).
forbidden_directive(dynamic, 1).         forbidden_directive(discontiguous, 1).
forbidden_directive(op, 3).              forbidden_directive(set_prolog_flag, 2).
forbidden_directive(style_check, 1).     forbidden_directive(initialization, 2).
forbidden_directive(redefine_system_predicate, 1).

goal_directive(initialization(G), G) :- !.
goal_directive(G, G).

pi_list(Spec, _, _) :- var(Spec), !, fail.
pi_list((A,B), M, PIs) :- !, pi_list(A, M, P1), pi_list(B, M, P2), append(P1, P2, PIs).
pi_list([], _, []) :- !.
pi_list([H|T], M, PIs) :- !, pi_list(H, M, P1), pi_list(T, M, P2), append(P1, P2, PIs).
pi_list(M0:PI, M, PIs) :- !, M0 == M, pi_list(PI, M, PIs).
pi_list(N/A, _, [N/A]) :- !, atom(N), integer(A), A >= 0.
pi_list(N//A0, _, [N/A]) :- atom(N), integer(A0), A0 >= 0, A is A0 + 2.

note_pred_loc(M, PI, File, Line) :-
    (   pred_loc(M, PI, _, _) -> true ; assertz(pred_loc(M, PI, File, Line)) ).

%   ---------------- loading ----------------

%   Errors0: errors found while reading (bad directives).  The sandbox
%   checks run anyway so that all problems are reported at once.
load_items(M, Items, Before, Limits, Errors0, Errors, Refs) :-
    findall(PI-(File:Line), ( member(clause(H, _, File, Line), Items), pi_of(H, PI) ), Heads0),
    first_occurrences(Heads0, Heads),
    findall(PIs, member(dynamic(PIs, _, _), Items), DynL0), append(DynL0, DynL),
    define_heads(Heads, M, Before, Stubs, DErrors, CErrors),
    check_items(Items, M, CErrors, []),
    append(Errors0, DErrors, Errors1),
    (   Errors1 == []
    ->  add_clauses(Items, M, Refs, Errors2),
        (   Errors2 == []
        ->  subtract(Stubs, DynL, ToCompile),
            maplist(qualify(M), ToCompile, QToCompile),
            compile_predicates(QToCompile),
            run_goals(Items, M, Limits, Errors)
        ;   Errors = Errors2
        )
    ;   sort_diags(Errors1, Errors), Refs = []
    ).

sort_diags(Ds, Sorted) :-
    map_list_to_pairs(diag_line, Ds, Ps),
    keysort(Ps, SPs),
    pairs_values(SPs, Sorted).
diag_line(diag(_, _, F, L, _, _), F-L).

qualify(M, PI, M:PI).

pi_of(H, N/A) :- functor(H, N, A).

first_occurrences([], []).
first_occurrences([PI-Loc|T], [PI-Loc|R]) :-
    exclude(same_pi(PI), T, T1),
    first_occurrences(T1, R).
same_pi(PI, PI-_).

%   Make every predicate that gets clauses exist before the sandbox check:
%   a new predicate becomes an empty dynamic predicate ("stub"), so that
%   safe_goal/1 accepts calls to it (number_of_rules(0)) without looking
%   into its (not yet added) clauses.  Each clause body is checked by
%   itself, so every call into the KB's own predicates is covered.
define_heads([], _, _, [], E, E).
define_heads([PI-(File:Line)|T], M, Before, Stubs, Errors, ErrorsT) :-
    PI = N/A, functor(H, N, A),
    (   memberchk(PI, Before)
    ->  (   predicate_property(M:H, dynamic)
        ->  Stubs = Stubs1, Errors = Errors1
        ;   ( pred_loc(M, PI, F0, L0) -> true ; F0 = "?", L0 = 0 ),
            format(string(Msg),
                   "predicate ~q is already defined at ~w:~w by an earlier consult; \c
                    clauses of a static predicate must be consulted together \c
                    (or declare it dynamic)", [PI, F0, L0]),
            Stubs = Stubs1,
            Errors = [diag(error, load, File, Line, 0, Msg)|Errors1]
        )
    ;   predicate_property(M:H, dynamic)          % declared dynamic in this consult
    ->  Stubs = [PI|Stubs1], Errors = Errors1
    ;   catch(( dynamic(M:PI), Problem = none ), E, Problem = E),
        (   Problem == none
        ->  Stubs = [PI|Stubs1], Errors = Errors1
        ;   message_string(Problem, Msg0),
            format(string(Msg), "cannot define ~q: ~w", [PI, Msg0]),
            Stubs = Stubs1,
            Errors = [diag(error, load, File, Line, 0, Msg)|Errors1]
        )
    ),
    define_heads(T, M, Before, Stubs1, Errors1, ErrorsT).

check_items([], _, E, E).
check_items([I|Is], M, Errors, ErrorsT) :-
    (   check_item(I, M, File, Line, What, Problem)
    ->  format(string(Msg), "~w: ~w", [What, Problem]),
        Errors = [diag(error, sandbox, File, Line, 0, Msg)|Errors1]
    ;   Errors = Errors1
    ),
    check_items(Is, M, Errors1, ErrorsT).

%   check_item(+Item, +M, -File, -Line, -What, -Problem) succeeds if unsafe.
check_item(clause(H, B, File, Line), M, File, Line, What, Problem) :-
    B \== true,
    functor(H, N, A),
    format(string(What), "clause for ~q", [N/A]),
    unsafe_goal(M, B, body, Problem).
check_item(goal(G, File, Line), M, File, Line, "directive", Problem) :-
    unsafe_goal(M, G, directive, Problem).

%!  unsafe_goal(+M, +Goal, +Context, -Problem) is semidet.
%
%   True if Goal, called in module M, is not acceptable. Two layers:
%   library(sandbox) (safe_goal/1) and our own deny list of predicates
%   that sandbox allows but that are harmful here (see denied/2).
unsafe_goal(_, _, _, _) :-
    sandbox_skipped, !, fail.
unsafe_goal(M, G0, Ctx, Problem) :-
    copy_term(G0, G),
    (   catch(( safe_goal(M:G) -> R = ok ; R = failed ), E, R = error(E)),
        R \== ok
    ->  sandbox_problem(R, Problem)
    ;   denied_call(M, G, Ctx, PI)
    ->  why_denied(PI, Why),
        format(string(Problem),
               "calls ~q, which is not allowed in a knowledge base (~w)", [PI, Why])
    ).

sandbox_problem(failed, "rejected by the sandbox").
sandbox_problem(error(E), Problem) :-
    sandbox_problem_(E, Problem), !.
sandbox_problem(error(E), Problem) :-
    message_string(E, Problem).

sandbox_problem_(error(permission_error(call, sandboxed, G), sandbox(_, Parents)), Problem) :-
    goal_pi(G, Inner),
    (   last(Parents, Direct0) -> goal_pi(Direct0, Direct) ; Direct = Inner ),
    (   Direct == Inner, database_goal(G)
    ->  format(string(Problem),
               "calls ~W, which is not allowed in a knowledge base \c
                (sandbox: only facts of the knowledge base's own module may be asserted)",
               [G, [quoted(true), max_depth(6)]])
    ;   Direct == Inner
    ->  format(string(Problem),
               "calls ~q, which is not allowed in a knowledge base (sandbox)", [Direct])
    ;   format(string(Problem),
               "calls ~q, which is not allowed in a knowledge base (sandbox: it reaches ~q)",
               [Direct, Inner])
    ).
sandbox_problem_(error(existence_error(procedure, G), _), Problem) :-
    goal_pi(G, PI),
    format(string(Problem), "calls undefined predicate ~q", [PI]).
sandbox_problem_(error(instantiation_error, sandbox(_, Parents)), Problem) :-
    (   Parents = [P|_], goal_pi(P, PI)
    ->  format(string(Problem),
               "calls a goal that is only known at run time (in ~q); \c
                meta-calls of unbound goals are not allowed", [PI])
    ;   Problem = "calls a goal that is only known at run time (unbound goal)"
    ).

database_goal(G) :-
    nonvar(G), ( G = _:G1 -> true ; G1 = G ),
    callable(G1), functor(G1, N, 1),
    memberchk(N, [assert, asserta, assertz, retract, retractall]).

goal_pi(G, PI) :- var(G), !, PI = '_'.
goal_pi(_:G, PI) :- !, goal_pi(G, PI).
goal_pi(N/A, N/A) :- !.
goal_pi(G, N/A) :- callable(G), !, functor(G, N, A).
goal_pi(G, G).

%   Predicates that library(sandbox) considers safe but we do not allow in
%   clause bodies / queries:
%     - sleep/1: with --no-signals it cannot be interrupted by the time
%       limit (the alarm is lost, see NOTES.md);
%     - the database: rules must be pure functions of the fluents that the
%       engine asserts; runtime asserts would leak between states and are
%       not bounded by the stack limit.  (Allowed in goal directives.)
denied(sleep/1, any).
denied(assert/1, body).   denied(asserta/1, body).  denied(assertz/1, body).
denied(asserta/2, body).  denied(assertz/2, body).  denied(retract/1, body).
denied(retractall/1, body). denied(erase/1, body).

why_denied(sleep/1, "it cannot be interrupted by the time limit") :- !.
why_denied(_, "rules may not modify the database").

%   Walk the goal through control constructs and meta-predicate arguments
%   (meta_predicate/1 declarations), looking for denied predicates.  The
%   sandbox guarantees that all meta-arguments are sufficiently bound.
denied_call(M, G, Ctx, PI) :-
    walk_goal(G, M, 0, PI0),
    PI0 = PI,
    once(( denied(PI, any) ; Ctx == body, denied(PI, body) )).

walk_goal(G, _, _, _) :- var(G), !, fail.
walk_goal(M1:G, _, Extra, PI) :- !, atom(M1), walk_goal(G, M1, Extra, PI).
walk_goal(G, M, Extra, PI) :-
    callable(G),
    functor(G, N, A0),
    A is A0 + Extra,
    (   PI = N/A
    ;   Extra =:= 0,
        catch(predicate_property(M:G, meta_predicate(Spec)), _, fail),
        arg(I, Spec, S),
        meta_arg(S, E),
        arg(I, G, Sub),
        strip_hats(S, Sub, Sub1),
        walk_goal(Sub1, M, E, PI)
    ).

meta_arg(S, S) :- integer(S).
meta_arg(^, 0).
meta_arg(//, 2).

strip_hats(^, G0, G) :- !, strip_hats_(G0, G).
strip_hats(_, G, G).
strip_hats_(G, G) :- var(G), !.
strip_hats_(_^G0, G) :- !, strip_hats_(G0, G).
strip_hats_(G, G).

%   Compile with the optimise flag: arithmetic is compiled to VM code (faster,
%   and errors in it are reported in the clause's own frame).
add_clauses(Items, M, Refs, Errors) :-
    current_prolog_flag(optimise, Old),
    setup_call_cleanup(set_prolog_flag(optimise, true),
                       add_clauses_(Items, M, Refs, Errors),
                       set_prolog_flag(optimise, Old)).

add_clauses_([], _, [], []).
add_clauses_([clause(H, B, File, Line)|Is], M, Refs, Errors) :- !,
    catch(( assertz(M:(H :- B), Ref), Problem = none ), E, Problem = E),
    (   Problem == none
    ->  assertz(clause_loc(Ref, M, File, Line)),
        pi_of(H, PI), note_pred_loc(M, PI, File, Line),
        Refs = [Ref|Refs1], Errors = Errors1
    ;   (   Problem = error(Formal, context(_, Extra))   % drop "assertz/2: "
        ->  message_string(error(Formal, context(_, Extra)), Msg0)
        ;   message_string(Problem, Msg0)
        ),
        functor(H, N, A),
        format(string(Msg), "clause for ~q: ~w", [N/A, Msg0]),
        Refs = Refs1,
        Errors = [diag(error, load, File, Line, 0, Msg)|Errors1]
    ),
    add_clauses_(Is, M, Refs1, Errors1).
add_clauses_([_|Is], M, Refs, Errors) :-
    add_clauses_(Is, M, Refs, Errors).

run_goals([], _, _, []).
run_goals([goal(G, File, Line)|Is], M, TL-SL, Errors) :- !,
    rmdp_note_directive(File, Line),    % for the watchdog's report
    guarded(M, q('', G), TL, SL, M:G, R),
    (   R == true
    ->  Errors = Errors1
    ;   R == false
    ->  format(string(Msg), "directive failed: ~W", [G, [quoted(true), max_depth(8)]]),
        Errors = [diag(error, runtime, File, Line, 0, Msg)|Errors1]
    ;   R = error(Kind, Msg, _, _, _),
        Errors = [diag(error, Kind, File, Line, 0, Msg)|Errors1]
    ),
    run_goals(Is, M, TL-SL, Errors1).
run_goals([_|Is], M, Limits, Errors) :-
    run_goals(Is, M, Limits, Errors).

declare_dynamic(M, PIs, Result) :-
    catch(( ensure_kb_module(M),
            forall(member(PI, PIs),
                   ( ( PI = N/A, atom(N), integer(A) -> true
                     ; throw(kb_error(usage, "not a predicate indicator: ~q"-[PI])) ),
                     dynamic(M:PI) )),
            Result = ok ),
          E, ( internal_diag(E, D), Result = error([D]) )).

                 /*******************************
                 *            QUERIES           *
                 *******************************/

%!  guarded(+M, +QueryGoal, +TL, +SL, :Call, -Result) is det.
%
%   Run Call once under a time limit TL (seconds, 0 = none) and stack
%   limit SL (bytes).  Result is true, false or error(Kind, Msg, File,
%   Line, Col).  The exception hook below records the innermost KB
%   frame for exceptions that are about to be caught here.

guarded(M, Q, TL, SL, Call, Result) :-
    guarded_(M, Q, TL, SL, with_limits(TL, SL, Call), Result).

%   guarded_/6: as guarded/6, but Call applies the limits itself.
guarded_(M, Q, TL, SL, Call, Result) :-
    (   catch(Call, E, true)
    ->  (   var(E)
        ->  Result = true
        ;   exception_result(E, M, Q, TL, SL, Result)
        )
    ;   Result = false
    ).

with_limits(TL, SL, Call) :-
    current_prolog_flag(stack_limit, Old),
    (   SL > 0, SL =\= Old
    ->  setup_call_cleanup(set_prolog_flag(stack_limit, SL),
                           with_time(TL, Call),
                           set_prolog_flag(stack_limit, Old))
    ;   with_time(TL, Call)
    ).

%   The time limit is enforced by a watchdog thread in C++ (engine.cpp):
%   rmdp_arm/1 only stores a deadline (no system call), the watchdog raises
%   a Prolog signal in this thread when it passes, and on_timeout/1 (the
%   signal handler) throws time_limit_exceeded.  library(time)'s
%   call_with_time_limit/2 works too but costs ~20 us per call.
with_time(TL, Call) :-
    (   TL > 0
    ->  setup_call_cleanup(rmdp_arm(TL), once(Call), rmdp_disarm)
    ;   once(Call)
    ).

:- public on_timeout/1.
on_timeout(_Signal) :-
    rmdp_timeout_stage(Stage),
    (   Stage =:= 1
    ->  throw(time_limit_exceeded)
    ;   Stage =:= 2                     % the goal caught time_limit_exceeded
    ->  throw('$aborted')               % and went on: this one cannot be caught
    ;   true                            % stale signal
    ).

:- multifile user:prolog_exception_hook/4.
:- dynamic user:prolog_exception_hook/4.

%   Called by the VM for every exception *before* unwinding, with the frame
%   that raised it and the frame that will catch it.  We only act if the
%   catcher is guarded_/6, record where in the KB we were, and fail (so the
%   exception is not changed).  Not called for stack overflows.
user:prolog_exception_hook(_, _, Frame, Catcher) :-
    integer(Catcher),
    prolog_frame_attribute(Catcher, predicate_indicator, rmdp_kb_rt:guarded_/6),
    rmdp_kb_rt:record_kb_frame(Frame, 0),
    fail.

record_kb_frame(F, D) :-
    D < 500,
    (   prolog_frame_attribute(F, predicate_indicator, M:PI),
        kb_module(M)
    ->  (   prolog_frame_attribute(F, clause, Ref) -> true ; Ref = none ),
        nb_setval(rmdp_kb_exc, loc(M, PI, Ref))
    ;   prolog_frame_attribute(F, parent, P),
        D1 is D + 1,
        record_kb_frame(P, D1)
    ).

take_exc_location(Loc) :-
    (   nb_current(rmdp_kb_exc, Loc0) -> true ; Loc0 = none ),
    nb_setval(rmdp_kb_exc, none),
    Loc = Loc0.

exception_result(E, M, Q, TL, SL, error(Kind, Msg, File, Line, 0)) :-
    take_exc_location(Loc0),
    (   E == time_limit_exceeded
    ->  Kind = time_limit,
        Loc = Loc0,
        loc_text(Loc, M, File, Line, Where),
        query_text(Q, QT),
        format(string(Msg), "time limit of ~w s exceeded in `~w`~w", [TL, QT, Where])
    ;   E = error(resource_error(R), Ctx), stack_resource(R)
    ->  Kind = stack_limit,
        overflow_location(Ctx, Loc),
        loc_text(Loc, M, File, Line, Where),
        MB is SL / (1024*1024),
        (   is_dict(Ctx), get_dict(depth, Ctx, Depth)
        ->  format(string(Extra), ", stack depth ~D", [Depth])
        ;   Extra = ""
        ),
        query_text(Q, QT),
        format(string(Msg), "stack limit of ~1f MB exceeded in `~w`~w~w",
               [MB, QT, Where, Extra]),
        garbage_collect,
        trim_stacks
    ;   Kind = runtime,
        error_location(E, Loc0, M, Q, Loc),
        loc_text(Loc, M, File, Line, Where),
        message_string(E, Text),
        query_text(Q, QT),
        format(string(Msg), "~w (in `~w`~w)", [Text, QT, Where])
    ).

stack_resource(R) :-
    memberchk(R, [stack, stack_overflow, global_stack, local_stack, trail_stack, memory]).

%   For stack overflows the VM puts a dict with the top frames in the
%   context; take the first frame that runs a KB predicate.
overflow_location(Ctx, Loc) :-
    is_dict(Ctx),
    (   get_dict(non_terminating, Ctx, Frames)
    ;   get_dict(stack, Ctx, Frames)
    ),
    member(frame(_, M:G, _), Frames),
    atom(M), kb_module(M), callable(G),
    !,
    functor(G, N, A),
    Loc = loc(M, N/A, none).
overflow_location(Ctx, lib(M:N/A)) :-
    is_dict(Ctx),
    (   get_dict(non_terminating, Ctx, [frame(_, M:G, _)|_])
    ;   get_dict(stack, Ctx, [frame(_, M:G, _)|_])
    ),
    callable(G), !,
    functor(G, N, A).
overflow_location(_, none).

%   For other errors prefer the recorded frame; else the error context;
%   else the predicate of the query itself.  (A builtin called as the last
%   goal of a clause replaces that clause's frame: last-call optimisation.)
error_location(_, Loc, _, _, Loc) :- Loc \== none, !.
error_location(error(_, context(M:PI, _)), _, _, _, loc(M, PI, none)) :-
    atom(M), kb_module(M), !.
error_location(_, _, M, q(_, G), loc(M, N/A, none)) :-
    callable(G), G \= (_,_), functor(G, N, A), pred_loc(M, N/A, _, _), !.
error_location(_, _, _, _, none).

%   Q is q(Text, Goal): Text is the query as the caller wrote it (or '').
query_text(q(Text, _), Text) :- Text \== '', !.
query_text(q(_, G), Text) :- !,
    copy_term(G, G1), numbervars(G1, 0, _, [singletons(true)]),
    format(string(Text), "~W", [G1, [quoted(true), max_depth(8), numbervars(true)]]).
query_text(G, Text) :-
    query_text(q('', G), Text).

loc_text(none, _, "", 0, "") :- !.
loc_text(lib(PI), _, "", 0, Where) :- !,
    format(string(Where), " while running ~q", [PI]).
loc_text(loc(M, PI, Ref), _, File, Line, Where) :-
    (   Ref \== none, clause_loc(Ref, _, File, Line)
    ->  What = "clause of"
    ;   pred_loc(M, PI, File, Line)
    ->  What = "predicate"
    ;   File = "", Line = 0, What = "predicate"
    ),
    (   Line > 0
    ->  format(string(Where), " while running ~w ~q (~w:~w)", [What, PI, File, Line])
    ;   format(string(Where), " while running ~q", [PI])
    ).

message_string(E, S) :-
    catch(message_to_codes_(E, S), _, format(string(S), "~q", [E])).
message_to_codes_(E, S) :-
    message_to_string(E, S0),
    split_string(S0, "", "\n ", [S]).

%   ---------------- text queries ----------------

%!  parse_query(+M, +Text, -Goal, -Bindings, -Error) is det.
parse_query(M, Text, Goal, Bindings, Error) :-
    catch(( term_string(Goal, Text, [module(M), variable_names(Bindings),
                                     syntax_errors(error)]),
            (   rmdp_too_deep(Goal, Max)
            ->  format(string(Msg), "query is nested more than ~D levels deep \c
                                     (the limit for knowledge-base text)", [Max]),
                Error = error(syntax, Msg, "<query>", 1, 0)
            ;   Error = none
            ) ),
          E,
          ( query_syntax_error(E, Text, Error) )).

query_syntax_error(error(syntax_error(What), Ctx), _, error(syntax, Msg, "<query>", 1, Col)) :- !,
    message_string(error(syntax_error(What), _), Msg0),
    (   Ctx = string(_, CharNo) -> Col is CharNo + 1 ; Col = 0 ),
    format(string(Msg), "~w in query", [Msg0]).
query_syntax_error(E, _, error(syntax, Msg, "<query>", 1, 0)) :-
    message_string(E, Msg).

%   Queries are checked like clause bodies.  Fast path: a conjunction of
%   calls to the KB's own predicates is safe without analysis (their
%   clauses have been checked when they were consulted).
check_query(M, G, Result) :-
    (   var(G)
    ->  Result = error(sandbox, "query is a variable", "<query>", 1, 0)
    ;   \+ callable(G)
    ->  format(string(Msg), "query ~q is not callable", [G]),
        Result = error(sandbox, Msg, "<query>", 1, 0)
    ;   local_goal(M, G)
    ->  Result = ok
    ;   unsafe_goal(M, G, body, Problem)
    ->  format(string(Msg), "query ~w", [Problem]),
        Result = error(sandbox, Msg, "<query>", 1, 0)
    ;   Result = ok
    ).

local_goal(_, G) :- var(G), !, fail.
local_goal(M, (A,B)) :- !, local_goal(M, A), local_goal(M, B).
local_goal(M, (A;B)) :- !, local_goal(M, A), local_goal(M, B).
local_goal(M, (A->B)) :- !, local_goal(M, A), local_goal(M, B).
local_goal(M, \+ A) :- !, local_goal(M, A).
local_goal(_, true) :- !.
local_goal(M, G) :-
    callable(G), G \= _:_,
    predicate_property(M:G, implementation_module(M)),
    \+ predicate_property(M:G, imported_from(_)),
    predicate_property(M:G, defined).

%   (no findall/3 here: it would copy the variables)
named_vars([], [], []).
named_vars([N=V|T], Vs, Ns) :-
    (   sub_atom(N, 0, _, _, '_')
    ->  named_vars(T, Vs, Ns)
    ;   Vs = [V|Vs1], Ns = [N|Ns1],
        named_vars(T, Vs1, Ns1)
    ).

run_text_query(M, Text, Max, TL, SL, Result) :-
    (   \+ kb_module(M)
    ->  format(string(Msg), "unknown knowledge-base module ~q", [M]),
        Result = error(usage, Msg, "", 0, 0)
    ;   parse_query(M, Text, Goal, Bindings, Err),
        (   Err \== none
        ->  Result = Err
        ;   check_query(M, Goal, Check),
            (   Check \== ok
            ->  Result = Check
            ;   named_vars(Bindings, Vars, Names),
                run_goal(M, Text, Goal, Vars, Max, TL, SL, R0),
                (   R0 = ok(Rows) -> Result = ok(Names, Rows) ; Result = R0 )
            )
        )
    ).

%!  prepare_query(+M, +Text, +ParamNames, -Result)
%   Result = ok(q(Goal, OutVars, ParamVars, OutNames)) | error(...)
prepare_query(M, Text, Params, Result) :-
    (   \+ kb_module(M)
    ->  format(string(Msg), "unknown knowledge-base module ~q", [M]),
        Result = error(usage, Msg, "", 0, 0)
    ;   parse_query(M, Text, Goal, Bindings, Err),
        (   Err \== none
        ->  Result = Err
        ;   check_query(M, Goal, Check),
            (   Check \== ok
            ->  Result = Check
            ;   maplist(param_var(Bindings), Params, PVars, PErrs),
                (   member(error(PE), PErrs)
                ->  Result = error(usage, PE, "<query>", 1, 0)
                ;   exclude(is_param(Params), Bindings, OutBindings),
                    named_vars(OutBindings, Vars, Names),
                    Result = ok(q(Goal, Vars, PVars, Names))
                )
            )
        )
    ).

param_var(Bindings, Name, V, ok) :- memberchk(Name=V, Bindings), !.
param_var(_, Name, _, error(Msg)) :-
    format(string(Msg), "parameter ~w does not occur in the query", [Name]).
is_param(Params, N=_) :- memberchk(N, Params).

%!  run_goal(+M, +Text, +Goal, +Template, +Max, +TL, +SL, -Result)
%   Result = ok(Rows) | error(...)    (failure gives ok([])).  Text is the
%   query text for messages.
run_goal(M, Text, Goal, Template, Max, TL, SL, Result) :-
    (   Max == inf
    ->  Call = findall(Template, M:Goal, Rows)
    ;   Call = findall(Template, limit(Max, M:Goal), Rows)
    ),
    guarded(M, q(Text, Goal), TL, SL, Call, R),
    (   R == true -> Result = ok(Rows)
    ;   R == false -> Result = ok([])
    ;   Result = R
    ).

                 /*******************************
                 *         STATE QUERIES        *
                 *******************************/

%!  prepare_state(+M, +FluentPIs, +DerivedPIs, -Result)
%   Result = ok(FluentHeads, DerivedGoals) | error(...)
prepare_state(M, Fluents, Derived, Result) :-
    catch(prepare_state_(M, Fluents, Derived, Result), E,
          ( message_string(E, Msg), Result = error(usage, Msg, "", 0, 0) )).

prepare_state_(M, Fluents, Derived, Result) :-
    (   \+ kb_module(M)
    ->  format(string(Msg), "unknown knowledge-base module ~q", [M]),
        Result = error(usage, Msg, "", 0, 0)
    ;   maplist(kb_pi_head, Fluents, FHeads),
        maplist(kb_pi_head, Derived, DGoals),
        (   member(FH, FHeads), \+ predicate_property(M:FH, dynamic)
        ->  functor(FH, N, A),
            format(string(Msg), "fluent ~q is not a dynamic predicate of ~q \c
                                 (declare it before consulting)", [N/A, M]),
            Result = error(usage, Msg, "", 0, 0)
        ;   member(DG, DGoals), \+ local_goal(M, DG)
        ->  functor(DG, N, A),
            format(string(Msg), "derived predicate ~q is not defined in ~q", [N/A, M]),
            Result = error(usage, Msg, "", 0, 0)
        ;   Result = ok(FHeads, DGoals)
        )
    ).

kb_pi_head(N/A, H) :- functor(H, N, A).

%!  eval_state(+M, +Facts, +FluentHeads, +Goals, +TL, +SL, -Result)
%   Assert Facts in M, collect all solutions of Goals (sorted, no
%   duplicates), then remove all fluent clauses.  Result = ok(Atoms) | error(...)
eval_state(M, Facts, FHeads, Goals, TL, SL, Result) :-
    guarded_(M, q("state query", Goals), TL, SL,
             setup_call_cleanup(assert_facts(Facts, M),
                                with_limits(TL, SL, derive(Goals, M, Atoms)),
                                clear_fluents(FHeads, M)),
             R),
    (   R == true -> Result = ok(Atoms)
    ;   R == false -> Result = ok([])
    ;   Result = R
    ).

assert_facts([], _).
assert_facts([F|Fs], M) :- assertz(M:F), assert_facts(Fs, M).

clear_fluents([], _).
clear_fluents([H|Hs], M) :- retractall(M:H), clear_fluents(Hs, M).

derive(Goals, M, Atoms) :-
    findall(G, ( member(G, Goals), call(M:G) ), L),
    sort(L, Atoms).

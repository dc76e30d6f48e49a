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
            declare_dynamic/4,          % +Module, +PIs, +Kind, -Result
            unload_kb/1,                % +Module
            run_text_query/6,           % +M, +Text, +Max, +TL, +SL, -Result
            prepare_query/6,            % +M, +Text, +ParamNames, +TL, +SL, -Result
            run_goal/8,                 % +M, +Text, +Goal, +Template, +Max, +TL, +SL, -Result
            prepare_state/4,            % +M, +FluentPIs, +DerivedPIs, -Result
            shared_fluents/3,           % +M, +FluentHeads, -SharedPIs
            eval_state/7,               % +M, +Facts, +FluentHeads, +Goals, +TL, +SL, -Result
            prepare_state_goals/3,      % +M, +Goals, -Key
            eval_states/8               % +M, +Key, +States, +FluentHeads, +Goals, +TL, +SL, -Result
          ]).
:- use_module(library(sandbox), [safe_goal/1]).
:- use_module(library(prolog_wrap), [wrap_predicate/4]).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(ordsets)).
:- use_module(library(pairs)).
:- use_module(library(assoc)).
:- use_module(library(solution_sequences), [limit/2, distinct/2]).

:- dynamic
    kb_module/1,                        % M: created by us
    clause_loc/4,                       % ClauseRef, M, File, Line
    pred_loc_/5,                        % Name, Arity, M, File, Line (first clause/decl)
    kb_dynamic/2,                       % M, Name/Arity: declared dynamic by KB text
    kb_fluent/2,                        % M, Name/Arity: declared by the engine (fluents)
    consult_ref/1,                      % ClauseRef added by the running consult
    general_safe/3,                     % M, Name, Arity: any call is safe (sandbox)
    state_key/2,                        % M, Key: a dispatcher of M's state goals
    state_goal/2.                       % Key, Goal: calls M:Goal (compiled, no call/1)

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

%   abolish/1 refuses thread-local predicates: they lose the clauses of this
%   thread (the only one running queries now) and stay declared.
unload_kb(M) :-
    (   kb_module(M)
    ->  forall(local_pi(M, PI), unload_pi(M, PI)),
        retractall(clause_loc(_, M, _, _)),
        retractall(pred_loc_(_, _, M, _, _)),
        retractall(kb_dynamic(M, _)),
        retractall(kb_fluent(M, _)),
        retractall(general_safe(M, _, _)),
        forall(retract(state_key(M, Key)), retractall(state_goal(Key, _)))
    ;   true
    ).

unload_pi(M, N/A) :-
    functor(H, N, A),
    (   predicate_property(M:H, (thread_local))
    ->  retractall(M:H)
    ;   abolish(M:N/A)
    ).

%   catch/3 for the runtime's own error handling: the engine's limit
%   exceptions always pass through, so that no handler here can turn an
%   exceeded time limit into an ordinary diagnostic and carry on.
:- meta_predicate rt_catch(0, ?, 0).
rt_catch(G, E, R) :-
    catch(G, E0, rt_recover(E0, E, R)).
:- meta_predicate rt_recover(?, ?, 0).
rt_recover(E0, E, R) :-
    (   limit_exception(E0)
    ->  throw(E0)
    ;   E = E0,
        call(R)
    ).

limit_exception(E) :- E == time_limit_exceeded, !.
limit_exception(E) :- E == '$aborted'.

                 /*******************************
                 *           CONSULT            *
                 *******************************/

%!  consult_sources(+M, +Sources, +TL, +SL, -Result)
%
%   TL/SL: time (s) and stack (bytes) limits.  Sources is a list
%   src(Text, File, FirstLine).  Loading has two phases, each under the
%   limits: (1) all sources are read (executing only declarations: op/3,
%   dynamic/1, ...), every clause body and goal directive is
%   sandbox-checked, and only if everything is fine the clauses are added;
%   (2) the goal directives run, each under its own limits.  On any error
%   the module is rolled back to its previous set of predicates.

consult_sources(M, Sources, TL, SL, Result) :-
    catch(ensure_kb_module(M), E, true),
    (   nonvar(E)
    ->  internal_diag(E, D), Result = error([D])
    ;   findall(PI, local_pi(M, PI), Before),
        retractall(consult_ref(_)),
        nb_setval(rmdp_kb_where, none),
        catch(consult_sources_(M, Sources, Before, TL-SL, Result), E2,
              ( rollback(M, Before),
                load_exception_diag(E2, TL, SL, D2),
                Result = error([D2]) )),
        retractall(consult_ref(_))
    ).

consult_sources_(M, Sources, Before, TL-SL, Result) :-
    with_limits(TL, SL, load_program(M, Sources, Before, Warnings, Errors0, Goals)),
    nb_setval(rmdp_kb_where, none),
    (   Errors0 == []
    ->  run_goals(Goals, M, TL-SL, Errors)
    ;   Errors = Errors0
    ),
    (   Errors == []
    ->  Result = ok(Warnings)
    ;   rollback(M, Before),
        append(Errors, Warnings, All),
        Result = error(All)
    ).

load_program(M, Sources, Before, Warnings, Errors, Goals) :-
    read_sources(Sources, M, Items, Diags0),
    partition(is_error, Diags0, Errors0, Warnings),
    (   memberchk(diag(error, syntax, _, _, _, _), Errors0)
    ->  Errors = Errors0                     % checks would report noise
    ;   load_items(M, Items, Before, Errors0, Errors)
    ),
    include(is_goal_item, Items, Goals).

is_goal_item(goal(_, _, _)).

%   An exception that ended the loading phase: an exceeded limit (reported
%   at the term or clause being read or checked), or an internal error.
load_exception_diag(E, TL, _, diag(error, time_limit, File, Line, 0, Msg)) :-
    limit_exception(E), !,
    where_loading(File, Line),
    format(string(Msg), "time limit of ~w s exceeded while loading the knowledge base", [TL]).
load_exception_diag(error(resource_error(R), _), _, SL, diag(error, stack_limit, File, Line, 0, Msg)) :-
    stack_resource(R), !,
    where_loading(File, Line),
    MB is SL / (1024*1024),
    format(string(Msg), "stack limit of ~1f MB exceeded while loading the knowledge base", [MB]),
    garbage_collect,
    trim_stacks.
load_exception_diag(E, _, _, D) :-
    internal_diag(E, D).

where_loading(File, Line) :-
    (   nb_current(rmdp_kb_where, File-Line)
    ->  true
    ;   File = "", Line = 0
    ).

is_error(diag(error, _, _, _, _, _)).

internal_diag(kb_error(Kind, Fmt-Args), diag(error, Kind, "", 0, 0, Msg)) :- !,
    format(string(Msg), Fmt, Args).
internal_diag(E, diag(error, load, "", 0, 0, Msg)) :-
    message_string(E, Msg).

rollback(M, Before) :-
    forall(retract(consult_ref(R)),
           ( catch(erase(R), _, true), retractall(clause_loc(R, _, _, _)) )),
    sort(Before, BeforeSet),
    forall(( local_pi(M, PI), \+ ord_memberchk(PI, BeforeSet) ),
           ( abolish(M:PI),
             PI = N/A, retractall(pred_loc_(N, A, M, _, _)),
             retractall(kb_dynamic(M, PI)) )).

%   ---------------- reading ----------------

read_sources([], _, [], []).
read_sources([src(Text, File, First)|Ss], M, Items, Diags) :-
    Off is First - 1,
    nb_setval(rmdp_kb_where, File-First),
    setup_call_cleanup(open_string(Text, S),
                       read_terms(S, M, File, Off, 0, Items, Items1, Diags, Diags1),
                       close(S)),
    read_sources(Ss, M, Items1, Diags1).

read_terms(S, M, File, Off, NErr, Items, ItemsT, Diags, DiagsT) :-
    rt_catch(read_term(S, T, [ module(M), term_position(P), singletons(Ss),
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
        nb_setval(rmdp_kb_where, File-Line),
        singleton_warnings(T, Ss, File, Line, Diags, Diags1),
        rt_catch(handle_term(T, M, File, Line, Items, Items1, Diags1, Diags2), E2,
                 ( message_string(E2, Msg),
                   Items1 = Items, Diags1 = [diag(error, load, File, Line, 0, Msg)|Diags2] )),
        read_terms(S, M, File, Off, NErr, Items1, ItemsT, Diags2, DiagsT)
    ).

read_error_diag(error(syntax_error(What), stream(_, L, LP, _)), _, File, Off,
                diag(error, syntax, File, Line, Col, Msg)) :- !,
    Line is L + Off, Col is LP + 1,
    message_string(error(syntax_error(What), _), Msg).
read_error_diag(E, _, _, _, _) :-
    limit_exception(E), !,
    throw(E).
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
    forall(member(PI, PIs),
           ( dynamic(M:PI),
             note_pred_loc(M, PI, File, Line),
             ( kb_dynamic(M, PI) -> true ; assertz(kb_dynamic(M, PI)) ) )).
declaration(discontiguous(Spec), M, File, Line, [discontiguous(PIs, File, Line)|T], T) :-
    pi_list(Spec, M, PIs),
    forall(member(PI, PIs), discontiguous(M:PI)).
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

note_pred_loc(M, N/A, File, Line) :-
    (   pred_loc_(N, A, M, _, _) -> true ; assertz(pred_loc_(N, A, M, File, Line)) ).

%   Keyed on the predicate name: first-argument indexing then finds it
%   at once however many predicates and knowledge bases there are.
pred_loc(M, N/A, File, Line) :-
    atom(N),
    pred_loc_(N, A, M, File, Line), !.

%   ---------------- loading ----------------

%   Errors0: errors found while reading (bad directives).  The sandbox
%   checks run anyway so that all problems are reported at once.  Every
%   step is linear (or n log n) in the number of items: a KB may have tens
%   of thousands of clauses.
load_items(M, Items, Before, Errors0, Errors) :-
    findall(PI-(File:Line), ( member(clause(H, _, File, Line), Items), pi_of(H, PI) ), Heads0),
    first_occurrences(Heads0, Heads),
    findall(PIs, member(dynamic(PIs, _, _), Items), DynL0), append(DynL0, DynL),
    late_dynamic(Items, LErrors),
    sort(Before, BeforeSet),
    define_heads(Heads, M, BeforeSet, Stubs, DErrors, CErrors),
    check_items(Items, M, CErrors, []),
    append([Errors0, LErrors, DErrors], Errors1),
    (   Errors1 == []
    ->  add_clauses(Items, M, Errors2),
        (   Errors2 == []
        ->  sort(Stubs, StubSet), sort(DynL, DynSet),
            ord_subtract(StubSet, DynSet, ToCompile),
            maplist(qualify(M), ToCompile, QToCompile),
            compile_predicates(QToCompile),
            Errors = []
        ;   Errors = Errors2
        )
    ;   sort_diags(Errors1, Errors)
    ).

%   A predicate whose clauses (or discontiguous declaration) come from one
%   file cannot be declared dynamic from another: the generated facts of a
%   domain (types, static facts, task parameters) must stay unmodifiable.
late_dynamic(Items, Errors) :-
    empty_assoc(A0),
    late_dynamic(Items, A0, Errors).

late_dynamic([], _, []).
late_dynamic([I|Is], A0, Errors) :-
    (   I = clause(H, _, File, Line)
    ->  pi_of(H, PI), note_first(PI, File:Line, A0, A), Errors = Errors1
    ;   I = discontiguous(PIs, File, Line)
    ->  foldl(note_first_(File:Line), PIs, A0, A), Errors = Errors1
    ;   I = dynamic(PIs, File, Line)
    ->  A = A0,
        findall(diag(error, load, File, Line, 0, Msg),
                ( member(PI, PIs),
                  get_assoc(PI, A0, F0:L0), F0 \== File,
                  format(string(Msg),
                         "cannot declare ~q dynamic: it is defined at ~w:~w, and only \c
                          predicates whose clauses are in the same file can be dynamic",
                         [PI, F0, L0]) ),
                Errors, Errors1)
    ;   A = A0, Errors = Errors1
    ),
    late_dynamic(Is, A, Errors1).

note_first_(Loc, PI, A0, A) :- note_first(PI, Loc, A0, A).
note_first(PI, Loc, A0, A) :-
    (   get_assoc(PI, A0, _) -> A = A0 ; put_assoc(PI, A0, Loc, A) ).

sort_diags(Ds, Sorted) :-
    map_list_to_pairs(diag_line, Ds, Ps),
    keysort(Ps, SPs),
    pairs_values(SPs, Sorted).
diag_line(diag(_, _, F, L, _, _), F-L).

qualify(M, PI, M:PI).

pi_of(H, N/A) :- functor(H, N, A).

%   The first PI-Loc pair of every PI, in order of first occurrence.
first_occurrences(Pairs, Firsts) :-
    empty_assoc(A0),
    first_occurrences(Pairs, A0, Firsts).
first_occurrences([], _, []).
first_occurrences([PI-Loc|T], A0, Firsts) :-
    (   get_assoc(PI, A0, _)
    ->  Firsts = Firsts1, A = A0
    ;   put_assoc(PI, A0, true, A), Firsts = [PI-Loc|Firsts1]
    ),
    first_occurrences(T, A, Firsts1).

%   Make every predicate that gets clauses exist before the sandbox check:
%   a new predicate becomes an empty dynamic predicate ("stub"), so that
%   safe_goal/1 accepts calls to it (number_of_rules(0)) without looking
%   into its (not yet added) clauses.  Each clause body is checked by
%   itself, so every call into the KB's own predicates is covered.
define_heads([], _, _, [], E, E).
define_heads([PI-(File:Line)|T], M, Before, Stubs, Errors, ErrorsT) :-
    PI = N/A, functor(H, N, A),
    (   predicate_property(M:H, (thread_local))
    ->  format(string(Msg), "predicate ~q is a thread-local fluent: the engine sets its \c
                             clauses for each state, a knowledge base cannot define them", [PI]),
        Stubs = Stubs1,
        Errors = [diag(error, load, File, Line, 0, Msg)|Errors1]
    ;   ord_memberchk(PI, Before)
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
    ;   rt_catch(( dynamic(M:PI), Problem = none ), E, Problem = E),
        (   Problem == none
        ->  Stubs = [PI|Stubs1], Errors = Errors1
        ;   (   Problem = error(Formal, _)         % the context names a system helper
            ->  message_string(error(Formal, _), Msg0)
            ;   message_string(Problem, Msg0)
            ),
            format(string(Msg), "cannot define ~q: ~w", [PI, Msg0]),
            Stubs = Stubs1,
            Errors = [diag(error, load, File, Line, 0, Msg)|Errors1]
        )
    ),
    define_heads(T, M, Before, Stubs1, Errors1, ErrorsT).

check_items([], _, E, E).
check_items([I|Is], M, Errors, ErrorsT) :-
    (   item_location(I, File, Line) -> nb_setval(rmdp_kb_where, File-Line) ; true ),
    (   check_item(I, M, File, Line, What, Problem)
    ->  format(string(Msg), "~w: ~w", [What, Problem]),
        Errors = [diag(error, sandbox, File, Line, 0, Msg)|Errors1]
    ;   Errors = Errors1
    ),
    check_items(Is, M, Errors1, ErrorsT).

item_location(clause(_, _, File, Line), File, Line).
item_location(goal(_, File, Line), File, Line).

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
    (   denied_call(M, G, pre, PI, Why)
    ->  format(string(Problem),
               "calls ~q, which is not allowed in a knowledge base (~w)", [PI, Why])
    ;   goal_leaves(G, Leaves),
        member(Leaf, Leaves),
        \+ general_safe_leaf(M, Leaf),
        rt_catch(( safe_goal(M:Leaf) -> R = ok ; R = failed ), E, R = error(E)),
        R \== ok
    ->  sandbox_problem(R, Problem)
    ;   denied_call(M, G, Ctx, PI, Why)
    ->  format(string(Problem),
               "calls ~q, which is not allowed in a knowledge base (~w)", [PI, Why])
    ).

%   The goals that library(sandbox) would evaluate while checking (it
%   computes set_prolog_stack/2 limits and looks up use_module/1 files)
%   are refused before it runs; the rest of the deny list after it.
%
%   library(sandbox) copies the rest of a conjunction at every `,` and
%   `\+`, which is quadratic in the length of a chain.  Checking the goals
%   of a control construct one by one is equivalent (the sandbox does not
%   run unifications, so a goal's instantiation does not depend on the
%   goals before it) and linear.  Repeated goals are checked once.
goal_leaves(G, Leaves) :-
    goal_leaves(G, L0, []),
    map_list_to_pairs(leaf_key, L0, Keyed),
    sort(1, @<, Keyed, Unique),
    pairs_values(Unique, Leaves).

goal_leaves(G, [G|T], T) :- var(G), !.
goal_leaves((A,B), L, T) :- !, goal_leaves(A, L, L1), goal_leaves(B, L1, T).
goal_leaves((A;B), L, T) :- !, goal_leaves(A, L, L1), goal_leaves(B, L1, T).
goal_leaves((A->B), L, T) :- !, goal_leaves(A, L, L1), goal_leaves(B, L1, T).
goal_leaves((A*->B), L, T) :- !, goal_leaves(A, L, L1), goal_leaves(B, L1, T).
goal_leaves(\+ A, L, T) :- !, goal_leaves(A, L, T).
goal_leaves(findall(X, G, Xs), [findall(X, true, Xs)|L], T) :- !, goal_leaves(G, L, T).
goal_leaves(forall(C, A), L, T) :- !, goal_leaves(C, L, L1), goal_leaves(A, L1, T).
goal_leaves(G, [G|T], T).

leaf_key(G, K) :- copy_term(G, K), numbervars(K, 0, _).

%   library(sandbox) finds the ~@ goals of a format text with
%   prolog_format:format_types/2, which delays the conversion of the text
%   to codes until the text is ground and meanwhile parses an open list of
%   codes.  For a format that is bound but not ground, such as f(_) or
%   [0'~|_], it enumerates format specifications without end.  Such a
%   format may still become a ~@ at run time, so it is refused, as an
%   unbound format is.
:- wrap_predicate(prolog_format:format_types(Format, _), rmdp_partial_format, Wrapped,
                  (   nonvar(Format), \+ ground(Format)
                  ->  throw(error(rmdp_partial_format(Format), _))
                  ;   Wrapped
                  )).

%   If the most general form of a call (all arguments unbound) is safe,
%   every call of that predicate is: the sandbox only refuses more when it
%   knows less.  Remembered per module for predicates that are not the
%   KB's own, so that a KB with many calls of the same builtins is checked
%   quickly.
general_safe_leaf(M, Leaf) :-
    callable(Leaf),
    Leaf \= _:_,
    functor(Leaf, N, A),
    (   general_safe(M, N, A)
    ->  true
    ;   functor(Gen, N, A),
        \+ predicate_property(M:Gen, implementation_module(M)),
        rt_catch(safe_goal(M:Gen), _, fail),
        assertz(general_safe(M, N, A))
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
    ;   ( Direct == Inner ; internal_pi(Inner) )
    ->  format(string(Problem),
               "calls ~q, which is not allowed in a knowledge base (sandbox)", [Direct])
    ;   format(string(Problem),
               "calls ~q, which is not allowed in a knowledge base (sandbox: it reaches ~q)",
               [Direct, Inner])
    ).
sandbox_problem_(error(rmdp_partial_format(_), _),
                 "calls format with a format text that is only partly known before it runs \c
                  (the sandbox cannot see whether it would run goals with ~@)").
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

%   System-internal helpers ('$...') mean nothing to a domain author.
internal_pi(N/_) :- atom(N), sub_atom(N, 0, _, _, $).

database_goal(G) :-
    nonvar(G), ( G = _:G1 -> true ; G1 = G ),
    callable(G1), functor(G1, N, 1),
    memberchk(N, [assert, asserta, assertz, retract, retractall]).

goal_pi(G, PI) :- var(G), !, PI = '_'.
goal_pi(_:G, PI) :- !, goal_pi(G, PI).
goal_pi(N/A, N/A) :- !.
goal_pi(G, N/A) :- callable(G), !, functor(G, N, A).
goal_pi(G, G).

%   Predicates that library(sandbox) considers safe but that are not
%   allowed here.  denied(PI, Context, Why): Context is `any`, `body`
%   (clause bodies and queries, not goal directives) or `closure` (only
%   when called through call/N or as a meta-predicate closure, where the
%   rewriting of kb_goal/4 cannot reach them).
denied(sleep/1, any, "it cannot be interrupted by the time limit").
denied(PI, body, "rules may not modify the database") :- database_pi(PI).
denied(PI, closure, "the database may only be changed by a direct call") :- database_pi(PI).
denied(put_attr/3, any, Why) :- attr_why(Why).
denied(put_attrs/2, any, Why) :- attr_why(Why).
denied(freeze/2, any, Why) :- attr_why(Why).
denied(when/2, any, Why) :- attr_why(Why).
denied(print_message/2, any, Why) :- message_why(Why).
denied(message_to_string/2, any, Why) :- message_why(Why).
denied(abort/0, any, "it would stop the whole program; use fail/0 or throw/1").
denied(set_prolog_flag/2, any, "it changes settings of the whole engine").
denied(set_prolog_stack/2, any, "it changes settings of the whole engine").
denied(use_module/1, any, Why) :- load_why(Why).
denied(use_module/2, any, Why) :- load_why(Why).
denied(ensure_loaded/1, any, Why) :- load_why(Why).
denied(load_files/2, any, Why) :- load_why(Why).
denied(consult/1, any, Why) :- load_why(Why).
denied(PI, any, "cleanup handlers would run outside the time limit") :-
    member(PI, [setup_call_cleanup/3, call_cleanup/2, setup_call_catcher_cleanup/4,
                   call_cleanup/3, undo/1]).
denied(PI, any, "tables would keep results from one query to the next") :-
    member(PI, [tabled_call/1, abolish_all_tables/0, abolish_table_subgoals/1,
                   abolish_private_tables/0, abolish_shared_tables/0,
                   abolish_module_tables/1, tnot/1, not_exists/1, current_table/2,
                   start_tabling/2, start_tabling/4]).
denied(PI, any, "its answer depends on the thread that runs the query, so results would \c
                 depend on the number of threads") :-
    member(PI, [thread_self/1, thread_statistics/3]).
denied(catch/3, closure, "catch/3 may only be called directly").
denied(catch_with_backtrace/3, closure, "catch_with_backtrace/3 may only be called directly").
denied(PI, closure, "it may only be called directly: the engine bounds its cost there") :-
    guarded_pi(PI).

pre_denied(PI) :-
    member(PI, [set_prolog_stack/2, use_module/1, use_module/2, ensure_loaded/1,
                   load_files/2, consult/1]).

database_pi(PI) :-
    member(PI, [assert/1, asserta/1, assertz/1, asserta/2, assertz/2,
                   retract/1, retractall/1, erase/1]).

attr_why("attribute and coroutining hooks run goals that the sandbox cannot check").
message_why("message terms can run goals that the sandbox cannot check").
load_why("code can only be loaded by a use_module directive for an allowed library").

%   Walk the goal through control constructs and meta-predicate arguments
%   (meta_predicate/1 declarations), looking for denied predicates.
denied_call(M, G, Ctx, PI, Why) :-
    walk_goal(G, M, 0, PI, Extra, Goal),
    denied_here(PI, Extra, Goal, Ctx, Why),
    !.

denied_here(PI, _, _, _, _) :- \+ deny_candidate(PI), !, fail.
denied_here(PI, _, _, pre, Why) :- !, pre_denied(PI), denied(PI, any, Why).
denied_here(PI, _, _, _, Why) :- denied(PI, any, Why).
denied_here(PI, _, _, body, Why) :- denied(PI, body, Why).
denied_here(PI, Extra, _, _, Why) :- Extra > 0, denied(PI, closure, Why).
denied_here(PI, 0, G, _, "~@ runs a goal that the sandbox cannot check") :-
    memberchk(PI, [format/2, format/3]),
    format_runs_goal(G).

%   All predicate indicators denied/3 can refuse, as an indexed table: the
%   deny list is consulted for every goal of every clause.
:- dynamic deny_candidate/1.
build_deny_index :-
    retractall(deny_candidate(_)),
    forall(distinct(PI, ( denied(PI, _, _) ; PI = format/2 ; PI = format/3 )),
           assertz(deny_candidate(PI))).
:- initialization(build_deny_index).

format_runs_goal(G) :-
    (   G = format(F, Args) -> true ; G = format(_, F, Args) ),
    nonvar(F),
    catch(sandbox:format_calls(F, Args, Calls), _, fail),
    Calls \== [].

%   walk_goal(+G, +M, +Extra, -PI, -Extra, -Goal): enumerate the goals
%   (and closures, with the number of Extra arguments) that G may call.
walk_goal(G, _, _, _, _, _) :- var(G), !, fail.
walk_goal(M1:G, _, Extra, PI, E, Goal) :- !, atom(M1), walk_goal(G, M1, Extra, PI, E, Goal).
walk_goal(G, M, Extra, PI, E, Goal) :-
    callable(G),
    functor(G, N, A0),
    A is A0 + Extra,
    (   PI = N/A, E = Extra, Goal = G
    ;   yall_body(G, Extra, Body, Extra1)
    ->  walk_goal(Body, M, Extra1, PI, E, Goal)
    ;   Extra =:= 0,
        catch(predicate_property(M:G, meta_predicate(Spec)), _, fail),
        arg(I, Spec, S),
        arg(I, G, Sub),
        (   S == //
        ->  dcg_goal(Sub, Sub1),
            walk_goal(Sub1, M, 0, PI, E, Goal)
        ;   meta_arg(S, Ex),
            strip_hats(S, Sub, Sub1),
            walk_goal(Sub1, M, Ex, PI, E, Goal)
        )
    ).

%   dcg_goal(+Body, -Goal): enumerate the goals in {}/1 and the
%   nonterminals (as Name/Arity+2 calls) of a grammar body.
dcg_goal(B, _) :- var(B), !, fail.
dcg_goal((A,B), G) :- !, ( dcg_goal(A, G) ; dcg_goal(B, G) ).
dcg_goal((A;B), G) :- !, ( dcg_goal(A, G) ; dcg_goal(B, G) ).
dcg_goal((A|B), G) :- !, ( dcg_goal(A, G) ; dcg_goal(B, G) ).
dcg_goal((A->B), G) :- !, ( dcg_goal(A, G) ; dcg_goal(B, G) ).
dcg_goal(\+ A, G) :- !, dcg_goal(A, G).
dcg_goal({G0}, G) :- !, G = G0.
dcg_goal(L, _) :- ( is_list(L) ; string(L) ), !, fail.
dcg_goal(call(G0), G) :- !, G = G0.
dcg_goal(NT, G) :- callable(NT), NT \= !, NT \= [], extend_nt(NT, G).

extend_nt(M:NT, M:G) :- !, extend_nt(NT, G).
extend_nt(NT, G) :- NT =.. L, append(L, [_, _], L2), G =.. L2.

%   A library(yall) lambda used as a closure: its body is called with
%   the lambda parameters bound, so it is walked as a plain goal.
yall_body(Ps>>Body, _, Body, 0) :- nonvar(Ps).
yall_body(_/Lambda, Extra, Body, E) :- nonvar(Lambda), yall_body(Lambda, Extra, Body, E).
yall_body(\_^Body, _, Body, 0).

meta_arg(S, S) :- integer(S).
meta_arg(^, 0).
meta_arg(//, 2).

strip_hats(^, G0, G) :- !, strip_hats_(G0, G).
strip_hats(_, G, G).
strip_hats_(G, G) :- var(G), !.
strip_hats_(_^G0, G) :- !, strip_hats_(G0, G).
strip_hats_(G, G).

                 /*******************************
                 *     REWRITING OF KB GOALS    *
                 *******************************/

%!  kb_goal(+Goal0, +M, +Context, -Goal) is det.
%
%   Rewrite a checked clause body, directive or query (Context: body,
%   directive or query) before it runs:
%
%     - catch/3 and catch_with_backtrace/3 never catch the engine's limit
%       exceptions (time limit, abort, stack overflow, refused sizes): the
%       recovery goal could otherwise restart the work forever;
%     - assert/retract in directives may only change predicates that the
%       knowledge base declared dynamic itself (not fluents, types, static
%       facts or task parameters);
%     - builtins whose single call can take unbounded time or memory
%       (guarded_pi/1) are replaced by versions that check their arguments.
%
%   The rewriting follows control constructs, meta-predicate arguments
%   and yall lambda bodies; the deny list refuses the closures it cannot
%   follow.  Library(sandbox) has already checked Goal0, so everything
%   it may call is known.

kb_goal(G, _, _, G) :- var(G), !.
kb_goal(M1:G0, _, Ctx, M1:G) :- !,
    (   atom(M1) -> kb_goal(G0, M1, Ctx, G) ; G = G0 ).
kb_goal((A0,B0), M, C, (A,B)) :- !, kb_goal(A0, M, C, A), kb_goal(B0, M, C, B).
kb_goal((A0;B0), M, C, (A;B)) :- !, kb_goal(A0, M, C, A), kb_goal(B0, M, C, B).
kb_goal((A0->B0), M, C, (A->B)) :- !, kb_goal(A0, M, C, A), kb_goal(B0, M, C, B).
kb_goal((A0*->B0), M, C, (A*->B)) :- !, kb_goal(A0, M, C, A), kb_goal(B0, M, C, B).
kb_goal(\+ A0, M, C, \+ A) :- !, kb_goal(A0, M, C, A).
kb_goal(catch(G0, Catcher, R0), M, C, G) :- !, kb_catch(G0, Catcher, R0, M, C, G).
kb_goal(catch_with_backtrace(G0, Catcher, R0), M, C, G) :- !, kb_catch(G0, Catcher, R0, M, C, G).
kb_goal(G0, M, directive, rmdp_kb_rt:kb_db(G0, M)) :-
    callable(G0), functor(G0, N, A), database_pi(N/A), !.
kb_goal(G0, _, _, G) :-
    guarded_goal(G0, G), !.
kb_goal(G0, M, C, G) :-
    callable(G0),
    compound(G0),
    catch(predicate_property(M:G0, meta_predicate(Spec)), _, fail),
    \+ predicate_property(M:G0, implementation_module(M)),
    !,
    compound_name_arguments(G0, N, Args0),
    Spec =.. [_|Specs],
    maplist(kb_meta_arg(M, C), Specs, Args0, Args),
    compound_name_arguments(G, N, Args).
kb_goal(G, _, _, G).

kb_catch(G0, Catcher, R0, M, C, catch(G, Ball, rmdp_kb_rt:kb_recover(Ball, Catcher, M:R))) :-
    kb_goal(G0, M, C, G),
    kb_goal(R0, M, C, R).

kb_meta_arg(M, C, 0, A0, A) :- !, kb_goal(A0, M, C, A).
kb_meta_arg(M, C, ^, A0, A) :- !, kb_hat_goal(A0, M, C, A).
kb_meta_arg(M, C, N, A0, A) :- integer(N), N > 0, !, kb_closure(A0, M, C, A).
kb_meta_arg(M, C, //, A0, A) :- !, kb_dcg_body(A0, M, C, A).
kb_meta_arg(_, _, _, A, A).

%   The goals in {}/1 of a grammar body given to phrase/2,3.
kb_dcg_body(B, _, _, B) :- var(B), !.
kb_dcg_body((A0,B0), M, C, (A,B)) :- !, kb_dcg_body(A0, M, C, A), kb_dcg_body(B0, M, C, B).
kb_dcg_body((A0;B0), M, C, (A;B)) :- !, kb_dcg_body(A0, M, C, A), kb_dcg_body(B0, M, C, B).
kb_dcg_body((A0|B0), M, C, (A|B)) :- !, kb_dcg_body(A0, M, C, A), kb_dcg_body(B0, M, C, B).
kb_dcg_body((A0->B0), M, C, (A->B)) :- !, kb_dcg_body(A0, M, C, A), kb_dcg_body(B0, M, C, B).
kb_dcg_body(\+ A0, M, C, \+ A) :- !, kb_dcg_body(A0, M, C, A).
kb_dcg_body({G0}, M, C, {G}) :- !, kb_goal(G0, M, C, G).
kb_dcg_body(B, _, _, B).

kb_hat_goal(G, _, _, G) :- var(G), !.
kb_hat_goal(V^G0, M, C, V^G) :- !, kb_hat_goal(G0, M, C, G).
kb_hat_goal(G0, M, C, G) :- kb_goal(G0, M, C, G).

kb_closure(G, _, _, G) :- var(G), !.
kb_closure(Ps>>B0, M, C, Ps>>B) :- !, kb_goal(B0, M, C, B).
kb_closure(Free/L0, M, C, Free/L) :- !, kb_closure(L0, M, C, L).
kb_closure(\X^B0, M, C, \X^B) :- !, kb_closure_hat(B0, M, C, B).
kb_closure(G, _, _, G).

kb_closure_hat(G, _, _, G) :- var(G), !.
kb_closure_hat(\X^B0, M, C, \X^B) :- !, kb_closure_hat(B0, M, C, B).
kb_closure_hat(G0, M, C, G) :- kb_goal(G0, M, C, G).

%!  kb_recover(+Ball, ?Catcher, :Recovery)
%   The recovery of a KB catch/3: limit exceptions pass through.
:- public kb_recover/3.
kb_recover(Ball, Catcher, Recovery) :-
    (   kb_uncatchable(Ball)
    ->  throw(Ball)
    ;   Ball = Catcher
    ->  call(Recovery)
    ;   throw(Ball)
    ).

kb_uncatchable(E) :- limit_exception(E), !.
kb_uncatchable(E) :- subsumes_term(error(resource_error(_), _), E), !.
kb_uncatchable(E) :- subsumes_term(kb_refused(_, _), E).

%!  kb_db(+Goal, +M)
%   assert/retract called by a goal directive of M.
:- public kb_db/2.
kb_db(G, M) :-
    functor(G, Op, Arity),
    arg(1, G, T),
    (   var(T) -> Head = T
    ;   T = (H :- _) -> Head = H
    ;   Head = T
    ),
    (   var(Head)
    ->  throw(error(instantiation_error, _))
    ;   Head = _:_
    ->  throw(kb_refused(sandbox, "only predicates of the knowledge base itself may be changed"))
    ;   callable(Head)
    ->  pi_of(Head, PI),
        (   kb_fluent(M, PI)
        ->  format(string(Msg), "~q cannot change ~q: it is a fluent, set by the engine \c
                                 for each state", [Op/Arity, PI]),
            throw(kb_refused(sandbox, Msg))
        ;   kb_dynamic(M, PI)
        ->  M:G
        ;   format(string(Msg), "~q cannot change ~q: only predicates declared dynamic \c
                                 in the knowledge base can be changed (types, static facts \c
                                 and task parameters cannot)", [Op/Arity, PI]),
            throw(kb_refused(sandbox, Msg))
        )
    ;   throw(error(type_error(callable, Head), _))
    ).

                 /*******************************
                 *     EXPENSIVE BUILTINS       *
                 *******************************/

%   A single call of some builtins runs in C for as long as its arguments
%   demand, and the time limit can only interrupt it when it returns: a
%   power such as 7^1000000000 (seconds, hundreds of MB), an atom of 10^9
%   characters (atoms live outside the Prolog stacks, so the stack limit
%   does not bound them), sorting 10^7 elements, writing a term with much
%   sharing.  KB calls of these builtins are rewritten (kb_goal/4) into
%   versions that first check the size of the work and refuse it with a
%   clear error.  The bounds are far above what a domain needs.

kb_max_int_bits(1048576).               % integers: 2^20 bits (315,653 digits)
kb_max_text(1000000).                   % characters of a new atom, or of written text
kb_max_digits(100000).                  % characters of a number to be parsed
kb_max_sort(1000000).                   % elements of a list to be sorted

guarded_pi(PI) :- guarded(PI, _).

guarded(is/2, kb_is).
guarded((<)/2, kb_cmp).    guarded((>)/2, kb_cmp).
guarded((=<)/2, kb_cmp).   guarded((>=)/2, kb_cmp).
guarded((=:=)/2, kb_cmp).  guarded((=\=)/2, kb_cmp).
guarded(format/1, kb_format).
guarded(format/2, kb_format).
guarded(format/3, kb_format).
guarded(atom_concat/3, kb_text).
guarded(atomic_list_concat/2, kb_text).
guarded(atomic_list_concat/3, kb_text).
guarded(atom_codes/2, kb_text).
guarded(atom_chars/2, kb_text).
guarded(char_code/2, kb_text).
guarded(name/2, kb_text).
guarded(atom_string/2, kb_text).
guarded(string_to_atom/2, kb_text).
guarded(term_to_atom/2, kb_text).
guarded(term_string/2, kb_text).
guarded(writeln/1, kb_text).
guarded(number_codes/2, kb_text).
guarded(number_chars/2, kb_text).
guarded(atom_number/2, kb_text).
guarded(number_string/2, kb_text).
guarded(atom_to_term/3, kb_text).
guarded(term_string/3, kb_text).
guarded(msort/2, kb_sort).
guarded(sort/2, kb_sort).
guarded(sort/4, kb_sort).
guarded(keysort/2, kb_sort).
guarded(predsort/3, kb_sort).

guarded_goal(G0, G) :-
    callable(G0),
    functor(G0, N, A),
    guarded(N/A, How),
    guarded_goal(How, G0, G).

guarded_goal(kb_is, X is E, G) :- !,
    (   cheap_expr(E) -> G = (X is E)
    ;   unknown_function(E) -> G = (X is E)   % reported when the clause is compiled
    ;   G = rmdp_kb_rt:kb_is(X, E)
    ).
guarded_goal(kb_cmp, G0, G) :- !,
    G0 =.. [Op, A, B],
    (   cheap_expr(A), cheap_expr(B) -> G = G0
    ;   ( unknown_function(A) ; unknown_function(B) ) -> G = G0
    ;   G = rmdp_kb_rt:kb_cmp(Op, A, B)
    ).
guarded_goal(kb_format, G0, rmdp_kb_rt:kb_format(G0)) :- !.
guarded_goal(kb_text, G0, rmdp_kb_rt:kb_text(G0)) :- !.
guarded_goal(kb_sort, G0, rmdp_kb_rt:kb_sort(G0)).

%   An expression known at load time that cannot grow: no variables, no
%   powers, shifts or products.
cheap_expr(E) :- number(E), !.
cheap_expr(E) :- var(E), !, fail.
cheap_expr(E) :- atom(E), !.
cheap_expr(E) :-
    compound(E),
    compound_name_arity(E, N, A),
    \+ growing(N, A),
    \+ ( arg(_, E, Arg), \+ cheap_expr(Arg) ).

growing(^, 2).  growing(**, 2).  growing(<<, 2).  growing(*, 2).  growing(powm, 3).

%   An expression with an unknown function keeps its compiled form, so that
%   the error is reported at load time, at the clause's line.
unknown_function(E) :- var(E), !, fail.
unknown_function(E) :- number(E), !, fail.
unknown_function(E) :- string(E), !, fail.
unknown_function([_]) :- !, fail.
unknown_function(E) :- atom(E), !, \+ current_arithmetic_function(E).
unknown_function(E) :-
    compound(E),
    (   \+ current_arithmetic_function(E)
    ->  true
    ;   arg(_, E, A), unknown_function(A)
    ).

:- public kb_is/2, kb_cmp/3, kb_format/1, kb_text/1, kb_sort/1.

kb_is(X, E) :-
    eval_fast(E, V),
    X = V.

kb_cmp(Op, A, B) :-
    eval_fast(A, VA),
    eval_fast(B, VB),
    compare_numbers(Op, VA, VB).

compare_numbers(<, A, B) :- A < B.
compare_numbers(>, A, B) :- A > B.
compare_numbers(=<, A, B) :- A =< B.
compare_numbers(>=, A, B) :- A >= B.
compare_numbers(=:=, A, B) :- A =:= B.
compare_numbers(=\=, A, B) :- A =\= B.

%   The common cases first: a number, or one operation on numbers.
eval_fast(E, V) :- number(E), !, V = E.
eval_fast(E, V) :- flat_number_expr(E), !, V is E.
eval_fast(E, V) :- eval_bounded(E, V).

flat_number_expr(E) :-
    compound(E),
    functor(E, N, A),
    (   A =:= 2
    ->  arg(1, E, X), number(X),
        arg(2, E, Y), number(Y),
        (   growing(N, 2) -> check_growth(N, [X, Y]) ; true )
    ;   A =:= 1
    ->  arg(1, E, X), number(X)
    ).

%   Evaluate bottom-up, one operation at a time, checking the size of
%   every integer result before it is computed.  The walk is Prolog code,
%   so the time limit interrupts it even on an expression with much
%   sharing.
eval_bounded(E, V) :- number(E), !, V = E.
eval_bounded(E, V) :- var(E), !, V is E.             % instantiation error
eval_bounded(E, V) :- \+ compound(E), !, V is E.     % atoms, strings
eval_bounded([X], V) :- !, eval_bounded(X, V).
eval_bounded(E, V) :-
    compound_name_arguments(E, N, Args),
    maplist(eval_fast, Args, Vs),
    check_growth(N, Vs),
    E1 =.. [N|Vs],
    V is E1.

check_growth(N, [A, B]) :-
    growing(N, 2), integer(A), integer(B), !,
    kb_max_int_bits(Max),
    int_bits(A, BA),
    (   N == *
    ->  int_bits(B, BB), Bits is BA + BB
    ;   N == <<
    ->  Bits is BA + max(B, 0)
    ;   abs(A) =< 1
    ->  Bits = 1
    ;   B < 0
    ->  Bits = 1
    ;   Bits is B * BA
    ),
    (   Bits =< Max
    ->  true
    ;   format(string(Msg), "the result of ~w would have about ~D bits, more than the limit of ~D",
               [N, Bits, Max]),
        throw(kb_refused(runtime, Msg))
    ).
check_growth(powm, [_, _, _]) :- !.     % bounded by the modulus
check_growth(_, _).

int_bits(I, B) :- ( I =:= 0 -> B = 1 ; B is msb(abs(I)) + 1 ).

%   format/1,2,3: column stops, fill and repeat counts (~Nc, ~*c, ~N|,
%   ~N+, ~Ne ...) are bounded, so that a short call cannot write 10^9
%   characters; written terms must be small as trees.
kb_format(G) :-
    (   G = format(F) -> Args = []
    ;   G = format(F, Args)
    ;   G = format(_, F, Args)
    ),
    (   is_list(Args) -> As = Args ; As = [Args] ),
    check_format(F, As),
    call(G).

check_format(F, Args) :-
    (   text_codes(F, Cs) -> true ; Cs = [] ),          % format/2 reports bad formats
    kb_max_text(Max),
    format_counts(Cs, Args, Max).

text_codes(T, Cs) :- atom(T), !, atom_codes(T, Cs).
text_codes(T, Cs) :- string(T), !, string_codes(T, Cs).
text_codes(T, Cs) :- is_list(T), T = [C|_], integer(C), !, Cs = T.
text_codes(T, Cs) :- is_list(T), T = [C|_], atom(C), !, atom_codes(A, T), atom_codes(A, Cs).

format_counts([], _, _) :- !.
format_counts([0'~|Cs0], Args0, Max) :- !,
    format_numarg(Cs0, Args0, N, Cs1, Args1),
    (   integer(N), N > Max
    ->  format(string(Msg), "format: the count ~D in the format is more than the limit of ~D",
               [N, Max]),
        throw(kb_refused(runtime, Msg))
    ;   true
    ),
    (   Cs1 = [D|Cs]
    ->  directive_args(D, K),
        take_args(K, Args1, Taken, Args),
        maplist(check_written(Max), Taken)
    ;   Cs = [], Args = Args1
    ),
    format_counts(Cs, Args, Max).
format_counts([_|Cs], Args, Max) :-
    format_counts(Cs, Args, Max).

format_numarg([0'*|Cs], [N|Args], N, Cs, Args) :- !.
format_numarg([0'`, _|Cs], Args, none, Cs, Args) :- !.
format_numarg(Cs0, Args, N, Cs, Args) :-
    digits(Cs0, Ds, Cs),
    (   Ds == [] -> N = none ; number_codes(N, Ds) ).

digits([C|Cs0], [C|Ds], Cs) :- code_type(C, digit), !, digits(Cs0, Ds, Cs).
digits(Cs, [], Cs).

directive_args(0'W, 2) :- !.
directive_args(D, 1) :- memberchk(D, `acdDefgipqrRsw@`), !.
directive_args(_, 0).

take_args(0, As, [], As) :- !.
take_args(_, [], [], []) :- !.
take_args(K, [A|As0], [A|T], As) :- K1 is K - 1, take_args(K1, As0, T, As).

check_written(Max, T) :-
    (   small_tree(T, Max)
    ->  true
    ;   format(string(Msg), "the term to write has more than the limit of ~D nodes (counting \c
                             shared subterms every time they occur)", [Max]),
        throw(kb_refused(runtime, Msg))
    ).

%   small_tree(+T, +Max): T, unfolded as a tree, has at most Max nodes,
%   where an atom or string counts its length.  Stops early.
small_tree(T, Max) :-
    nb_setval(rmdp_kb_budget, Max),
    small_tree_(T).
small_tree_(T) :-
    (   var(T) -> Cost = 1
    ;   atom(T) -> atom_length(T, Cost)
    ;   string(T) -> string_length(T, Cost)
    ;   atomic(T) -> Cost = 1
    ;   compound_name_arity(T, _, A), Cost = A
    ),
    nb_getval(rmdp_kb_budget, B0),
    B is B0 - Cost,
    B >= 0,
    nb_setval(rmdp_kb_budget, B),
    (   compound(T)
    ->  forall(arg(_, T, X), small_tree_(X))
    ;   true
    ).

%   Builtins that make atoms or written text, or parse numbers.
kb_text(G) :-
    check_text(G),
    call(G).

check_text(atom_concat(A, B, _)) :- !,
    (   atomic(A), atomic(B) -> text_sum([A, B], 0, N), max_text(N, atom_concat/3)
    ;   true
    ).
check_text(atomic_list_concat(L, R)) :- !,
    (   atomic(R) -> true
    ;   is_list(L) -> text_sum(L, 0, N), max_text(N, atomic_list_concat/2)
    ;   true
    ).
check_text(atomic_list_concat(L, Sep, R)) :- !,
    (   nonvar(R), atomic(R) -> true                          % split mode
    ;   is_list(L), atomic(Sep)
    ->  length(L, Len), text_sum([Sep], 0, S), text_sum(L, 0, N0),
        N is N0 + S * max(Len - 1, 0), max_text(N, atomic_list_concat/3)
    ;   true
    ).
check_text(G) :-
    functor(G, Name, 2),
    memberchk(Name, [atom_codes, atom_chars, name, atom_string, string_to_atom]), !,
    arg(1, G, A), arg(2, G, T),
    (   var(A), nonvar(T)
    ->  text_size(T, N), max_text(N, Name/2)
    ;   true
    ).
check_text(char_code(_, _)) :- !.
check_text(G) :-
    functor(G, Name, 2),
    memberchk(Name, [number_codes, number_chars, atom_number, number_string]), !,
    arg(1, G, A), arg(2, G, T),
    (   Name == number_codes -> Num = A, Text = T
    ;   Name == number_chars -> Num = A, Text = T
    ;   Name == atom_number -> Num = T, Text = A
    ;   Num = A, Text = T
    ),
    (   var(Num), nonvar(Text)
    ->  text_size(Text, N), kb_max_digits(Max),
        (   N =< Max
        ->  true
        ;   format(string(Msg), "~q: the number text has ~D characters, more than the limit of ~D",
                   [Name/2, N, Max]),
            throw(kb_refused(runtime, Msg))
        )
    ;   true
    ).
check_text(term_to_atom(T, A)) :- !,
    (   var(A) -> kb_max_text(Max), check_written(Max, T) ; true ).
check_text(term_string(S, T)) :- !, check_text(term_string(S, T, [])).
check_text(term_string(S, T, _)) :- !,
    (   var(S) -> kb_max_text(Max), check_written(Max, T) ; true ).
check_text(atom_to_term(_, _, _)) :- !.
check_text(writeln(T)) :- !,
    kb_max_text(Max), check_written(Max, T).
check_text(_).

text_sum([], N, N).
text_sum([X|Xs], N0, N) :-
    (   atomic(X) -> text_size(X, L) ; L = 0 ),
    N1 is N0 + L,
    text_sum(Xs, N1, N).

text_size(X, N) :- atom(X), !, atom_length(X, N).
text_size(X, N) :- string(X), !, string_length(X, N).
text_size(X, N) :- number(X), !, atom_length(X, N).
text_size(X, N) :- is_list(X), !, length(X, N).
text_size(_, 0).

max_text(N, PI) :-
    kb_max_text(Max),
    (   N =< Max
    ->  true
    ;   format(string(Msg), "~q: the result would have ~D characters, more than the limit of ~D",
               [PI, N, Max]),
        throw(kb_refused(runtime, Msg))
    ).

kb_sort(G) :-
    (   G = sort(_, _, L, _) -> true
    ;   G = predsort(_, L, _) -> true
    ;   arg(1, G, L)
    ),
    (   is_list(L)
    ->  length(L, N), kb_max_sort(Max),
        (   N =< Max
        ->  true
        ;   functor(G, Name, Arity),
            format(string(Msg), "~q: the list has ~D elements, more than the limit of ~D",
                   [Name/Arity, N, Max]),
            throw(kb_refused(runtime, Msg))
        )
    ;   true
    ),
    call(G).

%   Compile with the optimise flag: arithmetic is compiled to VM code (faster,
%   and errors in it are reported in the clause's own frame).
add_clauses(Items, M, Errors) :-
    current_prolog_flag(optimise, Old),
    setup_call_cleanup(set_prolog_flag(optimise, true),
                       add_clauses_(Items, M, Errors),
                       set_prolog_flag(optimise, Old)).

add_clauses_([], _, []).
add_clauses_([clause(H, B0, File, Line)|Is], M, Errors) :- !,
    nb_setval(rmdp_kb_where, File-Line),
    kb_goal(B0, M, body, B),
    rt_catch(( assertz(M:(H :- B), Ref), Problem = none ), E, Problem = E),
    (   Problem == none
    ->  assertz(consult_ref(Ref)),
        assertz(clause_loc(Ref, M, File, Line)),
        pi_of(H, PI), note_pred_loc(M, PI, File, Line),
        Errors = Errors1
    ;   (   Problem = error(Formal, context(_, Extra))   % drop "assertz/2: "
        ->  message_string(error(Formal, context(_, Extra)), Msg0)
        ;   message_string(Problem, Msg0)
        ),
        functor(H, N, A),
        format(string(Msg), "clause for ~q: ~w", [N/A, Msg0]),
        Errors = [diag(error, load, File, Line, 0, Msg)|Errors1]
    ),
    add_clauses_(Is, M, Errors1).
add_clauses_([_|Is], M, Errors) :-
    add_clauses_(Is, M, Errors).

run_goals([], _, _, []).
run_goals([goal(G, File, Line)|Is], M, TL-SL, Errors) :- !,
    rmdp_note_directive(File, Line),    % for the watchdog's report
    kb_goal(G, M, directive, GX),
    guarded(M, q('', G), TL, SL, M:GX, R),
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

%   Kind is dynamic or thread_local: a thread-local fluent has clauses of
%   its own in each thread, so that workers of Engine::parallel evaluate
%   different states at once.
declare_dynamic(M, PIs, Kind, Result) :-
    catch(( ensure_kb_module(M),
            forall(member(PI, PIs),
                   ( ( PI = N/A, atom(N), integer(A) -> true
                     ; throw(kb_error(usage, "not a predicate indicator: ~q"-[PI])) ),
                     declare_fluent(Kind, M, PI),
                     ( kb_fluent(M, PI) -> true ; assertz(kb_fluent(M, PI)) ) )),
            Result = ok ),
          E, ( internal_diag(E, D), Result = error([D]) )).

%   A predicate keeps its kind: SWI-Prolog turns a dynamic predicate into a
%   thread-local one only while it has no clauses, and keeps a thread-local
%   one when it is declared dynamic.
declare_fluent(Kind, M, N/A) :-
    functor(H, N, A),
    (   predicate_property(M:H, (thread_local))
    ->  Was = (thread_local)
    ;   predicate_property(M:H, dynamic)
    ->  Was = (dynamic)
    ;   Was = none
    ),
    (   Was \== none, Was \== Kind
    ->  throw(kb_error(usage, "~q is already declared ~w, not ~w"-[N/A, Was, Kind]))
    ;   Kind == (thread_local)
    ->  thread_local(M:N/A)
    ;   dynamic(M:N/A)
    ).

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
%   rmdp_timeout_stage/1 (watchdog.cpp) gives 0 for a stale signal, 1 to
%   throw time_limit_exceeded, and 2 when that was thrown for the same arm
%   and something went on anyway: only then is '$aborted' (which catch/3
%   cannot stop) used.  On a loaded machine the first signal may be handled
%   only when the watchdog is already past its abort delay: that is still
%   the first throw (stage 1).
on_timeout(_Signal) :-
    rmdp_timeout_stage(Stage),
    (   Stage =:= 0
    ->  true                            % stale signal
    ;   Stage =:= 2
    ->  throw('$aborted')
    ;   throw(time_limit_exceeded)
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
    (   E = kb_refused(Kind0, Text)
    ->  Kind = Kind0,
        error_location(E, Loc0, M, Q, Loc),
        loc_text(Loc, M, File, Line, Where),
        query_text(Q, QT),
        format(string(Msg), "~w (in `~w`~w)", [Text, QT, Where])
    ;   E == time_limit_exceeded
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
        kb_exception_text(E, Text),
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
    rt_catch(message_to_codes_(E, S), _, format(string(S), "~q", [E])).

%!  kb_exception_text(+Ball, -Text)
%   Text for an exception that KB code may have thrown itself.  Only
%   standard error terms are translated as messages: a message term can
%   run goals (format/2 with ~@), and the translation must not run KB
%   goals outside the sandbox.  Arguments are cut at depth 8 so that a
%   huge culprit term cannot make a huge message.
kb_exception_text(E, Text) :-
    shallow_copy(E, 8, E0),
    (   E0 = error(F, context(M:PI, Msg)), atom(M), kb_module(M)   % the KB's module is internal
    ->  E1 = error(F, context(PI, Msg))
    ;   E1 = E0
    ),
    (   E1 = error(Formal, _), nonvar(Formal),
        functor(Formal, N, A), standard_error(N, A),
        \+ ( Formal = format(F), \+ atomic(F) )
    ->  message_string(E1, Text)
    ;   format(string(Text), "unhandled exception ~W",
               [E1, [quoted(true), max_depth(8), portray(false)]])
    ).

standard_error(instantiation_error, 0).
standard_error(uninstantiation_error, 1).
standard_error(type_error, 2).
standard_error(domain_error, 2).
standard_error(existence_error, 2).
standard_error(existence_error, 3).
standard_error(permission_error, 3).
standard_error(representation_error, 1).
standard_error(evaluation_error, 1).
standard_error(resource_error, 1).
standard_error(format, 1).

%   A copy of T in which subterms deeper than D are replaced by '...',
%   and arguments after the 64th are dropped.
shallow_copy(T, _, T) :- \+ compound(T), !.
shallow_copy(_, 0, '...') :- !.
shallow_copy(T, D, C) :-
    D1 is D - 1,
    compound_name_arguments(T, N, As),
    length(As, Len),
    (   Len > 64
    ->  length(Keep, 64), append(Keep, _, As), append(Keep, ['...'], As1)
    ;   As1 = As
    ),
    maplist(shallow_copy_(D1), As1, Cs),
    compound_name_arguments(C, N, Cs).
shallow_copy_(D, T, C) :- shallow_copy(T, D, C).
message_to_codes_(E, S) :-
    message_to_string(E, S0),
    split_string(S0, "", "\n ", [S]).

%   ---------------- text queries ----------------

%!  parse_query(+M, +Text, -Goal, -Bindings, -Error) is det.
%   The time limit of the caller passes through (rt_catch/3).
parse_query(M, Text, Goal, Bindings, Error) :-
    rt_catch(( term_string(Goal, Text, [module(M), variable_names(Bindings),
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

%!  checked_query(+M, +Text, +TL, +SL, -Goal, -Bindings, -Result) is det.
%   Parse and check the query Text under the query's time and stack
%   limits: reading and the sandbox check run library code on text of the
%   query's author, and must end as the query itself would.  Result is ok
%   or error(Kind, Msg, File, Line, Col).
checked_query(M, Text, TL, SL, Goal, Bindings, Result) :-
    guarded(M, q(Text, true), TL, SL,
            ( parse_query(M, Text, Goal, Bindings, Err),
              (   Err \== none
              ->  R0 = Err
              ;   check_query(M, Goal, R0)
              ) ),
            R),
    (   R == true
    ->  Result = R0
    ;   R == false
    ->  Result = error(sandbox, "query could not be checked", "<query>", 1, 0)
    ;   Result = R
    ).

run_text_query(M, Text, Max, TL, SL, Result) :-
    (   \+ kb_module(M)
    ->  format(string(Msg), "unknown knowledge-base module ~q", [M]),
        Result = error(usage, Msg, "", 0, 0)
    ;   checked_query(M, Text, TL, SL, Goal, Bindings, Check),
        (   Check \== ok
        ->  Result = Check
        ;   (   named_vars(Bindings, Vars, Names),
                kb_goal(Goal, M, query, GoalX),
                run_goal(M, Text, GoalX, Vars, Max, TL, SL, R0),
                (   R0 = ok(Rows) -> Result = ok(Names, Rows) ; Result = R0 )
            )
        )
    ).

%!  prepare_query(+M, +Text, +ParamNames, +TL, +SL, -Result)
%   Result = ok(q(Goal, OutVars, ParamVars, OutNames)) | error(...).  TL
%   and SL bound the parsing and checking of Text.
prepare_query(M, Text, Params, TL, SL, Result) :-
    (   \+ kb_module(M)
    ->  format(string(Msg), "unknown knowledge-base module ~q", [M]),
        Result = error(usage, Msg, "", 0, 0)
    ;   checked_query(M, Text, TL, SL, Goal, Bindings, Check),
        (   Check \== ok
        ->  Result = Check
        ;   (   maplist(param_var(Bindings), Params, PVars, PErrs),
                (   member(error(PE), PErrs)
                ->  Result = error(usage, PE, "<query>", 1, 0)
                ;   exclude(is_param(Params), Bindings, OutBindings),
                    named_vars(OutBindings, Vars, Names),
                    kb_goal(Goal, M, query, GoalX),
                    Result = ok(q(GoalX, Vars, PVars, Names))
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
            format(string(Msg), "fluent ~q is not a dynamic predicate of the knowledge base \c
                                 (declare it before consulting)", [N/A]),
            Result = error(usage, Msg, "", 0, 0)
        ;   member(DG, DGoals), \+ local_goal(M, DG)
        ->  functor(DG, N, A),
            format(string(Msg), "derived predicate ~q is not defined in the knowledge base", [N/A]),
            Result = error(usage, Msg, "", 0, 0)
        ;   Result = ok(FHeads, DGoals)
        )
    ).

kb_pi_head(N/A, H) :- functor(H, N, A).

%   The fluents of FluentHeads that every thread shares (not thread-local).
shared_fluents(M, FHeads, Shared) :-
    findall(N/A, ( member(H, FHeads),
                   \+ predicate_property(M:H, (thread_local)),
                   functor(H, N, A) ),
            Shared).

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

%!  prepare_state_goals(+M, +Goals, -Key)
%   A dispatcher over the derived goals of a state query: state_goal(Key, G)
%   has a clause per goal whose body is M:G compiled, so that a state's
%   derivation costs no meta-call per goal.  Removed with the module.
prepare_state_goals(M, Goals, Key) :-
    flag(rmdp_state_key, Key, Key + 1),
    assertz(state_key(M, Key)),
    forall(member(G, Goals), assertz((state_goal(Key, G) :- M:G))).

%!  eval_states(+M, +Key, +States, +FluentHeads, +Goals, +TL, +SL, -Result)
%   Evaluates each state of States in turn as eval_state/7 does, in one
%   call: a state is a list of fact lists, one per fluent head of
%   FluentHeads in its order.  The time limit TL applies to each state.  A
%   fluent whose facts are those of the previous state keeps its clauses
%   (the clauses and their order are the same as if asserted anew); all are
%   removed at the end.  Result = ok(Answers) | error(Kind, Msg, File,
%   Line, Col, I) for the state I (from 0) that raised it.  Answers holds
%   I-Atom for every answer Atom of state I, sorted: by state, then each
%   state's answers in the standard order without duplicates, which is
%   what sorting the state's own answers gives.
%
%   One findall/3 over the whole batch: its generator asserts each state in
%   turn and then backtracks into its goals, so that a state costs no
%   findall, no sort and no list of its own.
eval_states(M, Key, States, FHeads, Goals, TL, SL, Result) :-
    Count = count(0),
    guarded_(M, q("state query", Goals), TL, SL,
             setup_call_cleanup(true,
                                with_stack_limit(SL, eval_all(States, FHeads, M, Key, TL, Count,
                                                              Answers)),
                                ( rmdp_disarm, clear_fluents(FHeads, M) )),
             R),
    (   R == true
    ->  Result = ok(Answers)
    ;   R = error(Kind, Msg, File, Line, Col)
    ->  arg(1, Count, I),
        Result = error(Kind, Msg, File, Line, Col, I)
    ;   Result = ok([])                 % unreachable: the findall succeeds
    ).

with_stack_limit(SL, Call) :-
    current_prolog_flag(stack_limit, Old),
    (   SL > 0, SL =\= Old
    ->  setup_call_cleanup(set_prolog_flag(stack_limit, SL), once(Call),
                           set_prolog_flag(stack_limit, Old))
    ;   once(Call)
    ).

eval_all(States, FHeads, M, Key, TL, Count, Answers) :-
    findall(A, state_answer(States, none, 0, FHeads, M, Key, TL, Count, A), L),
    sort(L, Answers).

%   state_answer(+States, +Prev, +I, +FHeads, +M, +Key, +TL, +Count, -I-G):
%   the answers of the first state of States (number I), then those of the
%   rest.  Count holds the number of the state being evaluated.  Arming the
%   watchdog again gives the next state its own deadline; the deadline of
%   the last one ends with rmdp_disarm in eval_states/8.
state_answer([S|_], Prev, I, FHeads, M, Key, TL, Count, I-G) :-
    nb_setarg(1, Count, I),
    set_fluents(S, Prev, FHeads, M),
    (   TL > 0
    ->  rmdp_arm(TL)
    ;   true
    ),
    state_goal(Key, G).
state_answer([S|Ss], _, I, FHeads, M, Key, TL, Count, A) :-
    I1 is I + 1,
    state_answer(Ss, S, I1, FHeads, M, Key, TL, Count, A).

set_fluents([], _, [], _).
set_fluents([Fs|Fss], Prev, [H|Hs], M) :-
    (   Prev = [P|Ps]
    ->  (   P == Fs
        ->  true
        ;   retractall(M:H),
            assert_facts(Fs, M)
        )
    ;   Ps = none,
        assert_facts(Fs, M)
    ),
    set_fluents(Fss, Ps, Hs, M).

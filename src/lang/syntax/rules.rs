//! Which grammar rules are punctuation, keywords and clauses, for the
//! builder and for the wording of syntax errors.

use super::Rule;

pub(super) fn is_token(rule: Rule) -> bool {
    matches!(
        rule,
        Rule::lbrace
            | Rule::rbrace
            | Rule::lparen
            | Rule::rparen
            | Rule::comma
            | Rule::equals
            | Rule::arrow
            | Rule::EOI
    ) || is_keyword_rule(rule)
}

pub(super) fn is_step_keyword_rule(rule: Rule) -> bool {
    matches!(
        rule,
        Rule::kw_approach
            | Rule::kw_grasp
            | Rule::kw_lift
            | Rule::kw_move
            | Rule::kw_rotate
            | Rule::kw_place
            | Rule::kw_insert
            | Rule::kw_release
            | Rule::kw_retreat
            | Rule::kw_wait
            | Rule::kw_pick_and_place
            | Rule::kw_pin_in_hole
            | Rule::kw_rotate_translate
    )
}

fn is_keyword_rule(rule: Rule) -> bool {
    is_step_keyword_rule(rule)
        || matches!(
            rule,
            Rule::kw_let
                | Rule::kw_robot
                | Rule::kw_object
                | Rule::kw_fixture
                | Rule::kw_controller
                | Rule::kw_sensor
                | Rule::kw_sim
                | Rule::kw_uncertainty
                | Rule::kw_task
                | Rule::kw_to
                | Rule::kw_in
                | Rule::kw_into
                | Rule::kw_with
                | Rule::kw_by
                | Rule::kw_on
                | Rule::kw_depth
                | Rule::kw_friction
                | Rule::kw_path
                | Rule::kw_force
                | Rule::kw_ramp
                | Rule::kw_over
                | Rule::kw_x
                | Rule::kw_from
                | Rule::kw_at
                | Rule::kw_size
                | Rule::kw_mass
                | Rule::kw_box
                | Rule::kw_hole
                | Rule::kw_width
                | Rule::kw_quintic
                | Rule::kw_exponential
        )
}

pub(super) fn is_clause(rule: Rule) -> bool {
    matches!(
        rule,
        Rule::in_clause
            | Rule::rotate_clause
            | Rule::path_clause
            | Rule::force_clause
            | Rule::friction_clause
    )
}

//! What the hash tests share: a message descriptor written out in a test, with the fn that
//! names it as a nested field's type.

/// `desc!(STATIC, fn_name, "pkg", "Type", ["field": FieldType, ...])`: a `MsgDesc` static without
/// constants or .msg text (neither enters the REP-2011 hash), and `fn fn_name()` returning it.
#[macro_export]
macro_rules! desc {
    ($id:ident, $f:ident, $pkg:literal, $name:literal, [$($field:literal: $ty:expr),* $(,)?]) => {
        static $id: seat_msgs::MsgDesc = seat_msgs::MsgDesc {
            package: $pkg,
            name: $name,
            fields: &[$(seat_msgs::desc::FieldDesc { name: $field, ty: $ty }),*],
            constants: &[],
            definition: "",
        };
        fn $f() -> &'static seat_msgs::MsgDesc {
            &$id
        }
    };
}

//! The checked-in modelDescription/<id>.xml (FMI 2.0) and modelDescription/fmi3/<id>.xml
//! (FMI 3.0) must be exactly what the variable tables generate.

#[test]
fn checked_in_model_descriptions_match_the_code() {
    for (f, face) in fmu_tool::fmus()
        .into_iter()
        .flat_map(|f| fmu_tool::FACES.map(|face| (f.clone(), face)))
    {
        let path = fmu_tool::xml_path_for(face, f.id);
        let checked_in = std::fs::read_to_string(&path).unwrap_or_else(|e| {
            panic!(
                "{}: {e}; run scripts/gen_model_description.sh",
                path.display()
            )
        });
        let generated = f.xml_for(face);
        if checked_in != generated {
            let line = checked_in
                .lines()
                .zip(generated.lines())
                .position(|(a, b)| a != b)
                .map_or_else(|| "length".to_string(), |i| format!("line {}", i + 1));
            panic!(
                "{} differs from the variable table of {} (first difference: {line}); \
                 run scripts/gen_model_description.sh and commit the result",
                path.display(),
                f.id
            );
        }
    }
}

# One folder per system (physics/, traffic/, spatial/, visibility/, render/, camera/), each over component
# arrays and depending only on engine/. Systems land with their issues.

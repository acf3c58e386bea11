"""gencase: DualSPHysics case definitions (``*_Def.xml``) to Case.xml + Case.bi4, as GenCase 5.4."""

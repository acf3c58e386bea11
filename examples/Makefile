# Batch runs of the slamming study. Every run is one call of a case folder's run.sh; a finished run
# leaves <case>/out/<tag>/done.stamp and is not run again (delete the folder to redo it). Study
# figures and tables go to <case>/out/<RES>_<study>_*.{png,csv}.
#
#   make -C examples main                  2-D cylinder at 5 m/s, quick, end to end (C_S plot)
#   make -C examples cylinder-froude -j2   C_S per Froude number, peak C_S vs Fr   (RES=quick|thesis)
#   make -C examples sensitivity           domain size, dp, coefh 1.2/0.85, coefsound 20/30, output
#                                          interval (20/80/200 PARTs: ComputeForces vs the gauge)
#   make -C examples all                   every study and the dam break
# One target per case (its default run): cylinder-entry-2d cylinder-fall-2d wedge-entry-2d
# cylinder-entry-3d dambreak-2d. Tools are taken from PATH (or GENCASE=..., DUALSPHYSICS=..., ...).

RES    ?= quick
PYTHON ?= python3
export PYTHON

C1 := 01_cylinder_entry_2d
C2 := 02_cylinder_fall_2d
C3 := 03_wedge_entry_2d
C4 := 04_cylinder_entry_3d
C5 := 05_dambreak_2d
POST_LIB := $(wildcard common/*.py)

# The study: what varies, per resolution preset (run.sh holds each case's defaults).
FROUDE_V        := 2 4 5 6 8 10
DOMAINS         := 2.0x0.5 4.0x1.0 8.0x2.0
DPS_quick       := 0.02 0.01 0.005
DPS_thesis      := 0.005 0.0035 0.0025 0.002
COEFHS          := 1.2 0.85
COEFSOUNDS      := 20 30
NPARTS_LIST     := 20 80 200
DEADRISES       := 10 20 30 40 50 60
DENSITIES       := 500 1000
DPS3D_quick     := 0.04 0.03
DPS3D_thesis    := 0.020 0.015
NPARTS_3D_ENDS  := 100
LENS_3D         := 1.0 2.0

# $(call run,CASE,SETTINGS): the stamp of the run of CASE with SETTINGS (VAR=value words); the rule
# that makes it is defined the first time a run is named, so studies sharing a run share its folder.
outdir = $(shell cd $(1) && env RES=$(RES) $(2) ./run.sh --outdir)
define run_rule
$(3): $(1)/run.sh $(wildcard $(1)/*_Def.xml) common/run_common.sh
	cd $(1) && env RES=$(RES) $(2) OUT=$$(@D) ./run.sh
	touch $$@
endef
run = $(strip $(eval _stamp := $(call outdir,$(1),$(2))/done.stamp)\
      $(if $(filter $(_stamp),$(_defined)),,$(eval _defined += $(_stamp))$(eval $(call run_rule,$(1),$(2),$(_stamp))))\
      $(_stamp))
# folders of a list of stamps
dirs = $(patsubst %/,%,$(dir $(1)))

# ---- runs -------------------------------------------------------------------------------------
MAIN_RUN   := $(call run,$(C1),RES=quick V=5)
FROUDE     := $(foreach v,$(FROUDE_V),$(call run,$(C1),V=$(v)))
S_DOMAIN   := $(foreach d,$(DOMAINS),$(call run,$(C1),V=5 TANKL=$(word 1,$(subst x, ,$(d))) DEPTH=$(word 2,$(subst x, ,$(d)))))
S_DP       := $(foreach dp,$(DPS_$(RES)),$(call run,$(C1),V=5 DP=$(dp)))
S_COEFH    := $(foreach c,$(COEFHS),$(call run,$(C1),V=5 COEFH=$(c)))
S_COEFSND  := $(foreach c,$(COEFSOUNDS),$(call run,$(C1),V=5 COEFSOUND=$(c)))
S_TOUT     := $(foreach n,$(NPARTS_LIST),$(call run,$(C1),V=5 NPARTS=$(n)))
WEDGES     := $(foreach b,$(DEADRISES),$(call run,$(C3),BETA=$(b)))
FALLS      := $(foreach r,$(DENSITIES),$(call run,$(C2),RHOB=$(r)))
RUNS3D     := $(foreach dp,$(DPS3D_$(RES)),$(call run,$(C4),V=5 DP=$(dp)))
RUN2D_V5   := $(call run,$(C1),V=5)
# 2-D at the 3-D runs' dp and h (h = coefh sqrt(dim) dp: 2-D coefh = 1.2 sqrt(3/2))
RUNS2D_3DH := $(foreach dp,$(DPS3D_$(RES)),$(call run,$(C1),V=5 DP=$(dp) COEFH=1.4697))
# the 3-D cylinder's mid-section (ComputeForces at the PARTs) needs many PARTs: the coarser 3-D dp
ENDS_3D    := $(call run,$(C4),V=5 DP=$(word 1,$(DPS3D_$(RES))) NPARTS=$(NPARTS_3D_ENDS))
ENDS_2D    := $(call run,$(C1),V=5 DP=$(word 1,$(DPS3D_$(RES))) COEFH=1.4697)
# longer cylinders (the Def file's is 0.5 m) at the ends run's settings: h/L halves and quarters
LENGTHS_3D := $(foreach l,$(LENS_3D),$(call run,$(C4),V=5 DP=$(word 1,$(DPS3D_$(RES))) NPARTS=$(NPARTS_3D_ENDS) LEN=$(l)))
DAMBREAK   := $(call run,$(C5),)

# ---- figures and tables of each study ------------------------------------------------------------
FIG_FROUDE := $(C1)/out/$(RES)_froude_peak.png
FIG_SENS   := $(foreach s,domain dp coefH coefSound tout,$(C1)/out/$(RES)_sens_$(s)_cs.png)
FIG_WEDGE  := $(C3)/out/$(RES)_deadrise_deadrise.png
FIG_FALL   := $(C2)/out/$(RES)_fall_penetration.png
FIG_3D     := $(C4)/out/$(RES)_3d_vs_2d_cs.png
FIG_ENDS   := $(C4)/out/$(RES)_3d_ends_cs.png
FIG_LENGTH := $(C4)/out/$(RES)_3d_length_cs.png

$(FIG_FROUDE): $(FROUDE) $(C1)/post.py $(POST_LIB)
	$(PYTHON) $(C1)/post.py froude -o $(C1)/out/$(RES)_froude $(call dirs,$(FROUDE))
$(C1)/out/$(RES)_sens_domain_cs.png: $(S_DOMAIN) $(C1)/post.py $(POST_LIB)
	$(PYTHON) $(C1)/post.py compare --vary domain -o $(C1)/out/$(RES)_sens_domain $(call dirs,$(S_DOMAIN))
$(C1)/out/$(RES)_sens_dp_cs.png: $(S_DP) $(C1)/post.py $(POST_LIB)
	$(PYTHON) $(C1)/post.py compare --vary dp -o $(C1)/out/$(RES)_sens_dp $(call dirs,$(S_DP))
$(C1)/out/$(RES)_sens_coefH_cs.png: $(S_COEFH) $(C1)/post.py $(POST_LIB)
	$(PYTHON) $(C1)/post.py compare --vary coefH -o $(C1)/out/$(RES)_sens_coefH $(call dirs,$(S_COEFH))
$(C1)/out/$(RES)_sens_coefSound_cs.png: $(S_COEFSND) $(C1)/post.py $(POST_LIB)
	$(PYTHON) $(C1)/post.py compare --vary coefSound -o $(C1)/out/$(RES)_sens_coefSound $(call dirs,$(S_COEFSND))
$(C1)/out/$(RES)_sens_tout_cs.png: $(S_TOUT) $(C1)/post.py $(POST_LIB)
	$(PYTHON) $(C1)/post.py compare --vary tout -o $(C1)/out/$(RES)_sens_tout $(call dirs,$(S_TOUT))
$(FIG_WEDGE): $(WEDGES) $(C3)/post.py $(POST_LIB)
	$(PYTHON) $(C3)/post.py deadrise -o $(C3)/out/$(RES)_deadrise $(call dirs,$(WEDGES))
$(FIG_FALL): $(FALLS) $(C2)/post.py $(POST_LIB)
	$(PYTHON) $(C2)/post.py study -o $(C2)/out/$(RES)_fall $(call dirs,$(FALLS))
$(FIG_3D): $(RUNS3D) $(RUN2D_V5) $(RUNS2D_3DH) $(C4)/post.py $(POST_LIB)
	$(PYTHON) $(C4)/post.py compare -o $(C4)/out/$(RES)_3d_vs_2d $(call dirs,$(RUNS3D) $(RUN2D_V5) $(RUNS2D_3DH))
$(FIG_ENDS): $(ENDS_3D) $(ENDS_2D) $(C4)/post.py $(POST_LIB)
	$(PYTHON) $(C4)/post.py compare -o $(C4)/out/$(RES)_3d_ends $(call dirs,$(ENDS_3D) $(ENDS_2D))
$(FIG_LENGTH): $(ENDS_3D) $(LENGTHS_3D) $(ENDS_2D) $(C4)/post.py $(POST_LIB)
	$(PYTHON) $(C4)/post.py compare -o $(C4)/out/$(RES)_3d_length $(call dirs,$(ENDS_3D) $(LENGTHS_3D) $(ENDS_2D))

# ---- targets -------------------------------------------------------------------------------------
.PHONY: main all cylinder-froude sensitivity wedge-deadrise cylinder-fall cylinder-3d \
        cylinder-entry-2d cylinder-fall-2d wedge-entry-2d cylinder-entry-3d dambreak-2d list

main: $(MAIN_RUN)
	@echo "C_S plot: $(dir $(MAIN_RUN))CS.png"
cylinder-froude: $(FIG_FROUDE)
sensitivity: $(FIG_SENS)
wedge-deadrise: $(FIG_WEDGE)
cylinder-fall: $(FIG_FALL)
cylinder-3d: $(FIG_3D) $(FIG_ENDS) $(FIG_LENGTH)
cylinder-entry-2d: $(RUN2D_V5)
cylinder-fall-2d: $(call run,$(C2),)
wedge-entry-2d: $(call run,$(C3),)
cylinder-entry-3d: $(call run,$(C4),)
dambreak-2d: $(DAMBREAK)
all: cylinder-froude sensitivity wedge-deadrise cylinder-fall cylinder-3d dambreak-2d

list:
	@printf '%s\n' $(_defined)
